// Inference latency of the npm package in Node, loaded as a user loads it:
//   node benches/node/predict.mjs [--pkg DIR] [--reps N] [--warmup-ms MS] MODEL.safetensors...
// Per model: median ms of `fromBytes` (loading the file), then of `predict` at K = 1, 16, 100,
// 200, 400 (states; batch 1), or of one frame at K = 16 and 150 (`predict`, and
// `predictEncoded` from a cached `encode`) and one 70-frame `predictPrefixes` trajectory (pixels). Each case warms up for 3 s first (Node tiers wasm up from its baseline
// compiler only after many calls); `--reps 1 --warmup-ms 0` is the smoke run of `make bench-smoke`.
import { readFile } from "node:fs/promises";
import { resolve } from "node:path";
import { pathToFileURL } from "node:url";

const args = process.argv.slice(2);
const option = (name, fallback) => {
  const at = args.indexOf(name);
  return at >= 0 ? args.splice(at, 2)[1] : fallback;
};
const pkg = option("--pkg", new URL("../../pkg", import.meta.url).pathname);
const defaults = { warmupMs: Number(option("--warmup-ms", 3000)), reps: Number(option("--reps", 9)) };
const { default: init, WorldModel } = await import(pathToFileURL(resolve(pkg, "dpwm.js")));
await init({ module_or_path: await readFile(resolve(pkg, "dpwm_bg.wasm")) });

function median(f, { warmupMs, reps } = defaults) {
  const until = performance.now() + warmupMs;
  while (performance.now() < until) f();
  const times = [];
  for (let i = 0; i < reps; i++) {
    const t = performance.now();
    f();
    times.push(performance.now() - t);
  }
  return times.sort((a, b) => a - b)[reps >> 1];
}

const rows = [];
for (const file of args) {
  const bytes = await readFile(file);
  const load = median(() => WorldModel.fromBytes(bytes).free(), { ...defaults, reps: Math.min(defaults.reps, 5) });
  const model = WorldModel.fromBytes(bytes);
  const { obsSpace, actionSpace, kind, parameters } = model.info;
  const actions = (k) =>
    actionSpace.type === "discrete"
      ? Uint8Array.from({ length: k }, (_, i) => i % actionSpace.n)
      : Float32Array.from({ length: k * actionSpace.dim }, (_, i) => Math.sin(i));
  const name = `${file.split("/").pop()} (${kind}, ${(parameters / 1e6).toFixed(1)} M)`;
  rows.push([name, "fromBytes (load)", load]);
  if (obsSpace.type === "state") {
    const obs = new Float32Array(obsSpace.dim).fill(0.1);
    for (const k of [1, 16, 100, 200, 400]) {
      const a = actions(k);
      rows.push([name, `predict K=${k}`, median(() => model.predict(obs, a))]);
    }
  } else {
    const frame = new Uint8Array(model.info.frames * obsSpace.height * obsSpace.width * 3).fill(40); // the frames it reads
    const a16 = actions(16), a70 = actions(70), a150 = actions(150);
    rows.push([name, "predict 1 frame, K=16", median(() => model.predict(frame, a16))]);
    rows.push([name, "predict 1 frame, K=150", median(() => model.predict(frame, a150))]);
    // The demo's replay: the first frame encoded once, then every frame from it.
    const start = model.encode(frame);
    rows.push([name, "predictEncoded 1 frame, K=16", median(() => model.predictEncoded(start, a16))]);
    rows.push([name, "predictEncoded 1 frame, K=150", median(() => model.predictEncoded(start, a150))]);
    start.free();
    rows.push([name, "predictPrefixes 70 frames", median(() => model.predictPrefixes(frame, a70), { ...defaults, reps: Math.min(defaults.reps, 5) })]);
  }
  model.free();
}
console.log(`| model | call | median ms (${pkg}) |\n|---|---|---:|`);
for (const [m, c, t] of rows) console.log(`| ${m} | ${c} | ${t.toFixed(2)} |`);
