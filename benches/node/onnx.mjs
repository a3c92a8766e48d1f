// The npm package against onnxruntime on the same model, in one Node process:
//   node benches/node/onnx.mjs MODEL.safetensors MODEL.onnx [--rounds N] [--reps N] [--warmup-ms MS]
// MODEL.onnx is MODEL.safetensors exported by tests/reference/export_onnx.py (a state DPWM with
// identity normalization, as `examples/init` writes it). Per K = 1, 16, 100, 200, 400 (batch 1):
// median and min–max ms of dpwm (wasm, one thread), onnxruntime-web (wasm, one thread) and
// onnxruntime-node (CPU, one thread), and the largest difference from dpwm's output. Each engine
// is warmed up for `--warmup-ms` (wasm tiers up), then timed in `--rounds` rounds that take the
// three in turn, `--reps` timed calls each after 5 untimed ones (the three models' weights do not
// fit in cache together), so all three see the same phases of the machine.
// Install: cd benches/node && ONNXRUNTIME_NODE_INSTALL=skip npm install (the CUDA download fails
// offline; the CPU binaries are in the package).
import { readFile } from "node:fs/promises";
import { createRequire } from "node:module";
import init, { WorldModel } from "dpwm";
import * as ortWeb from "onnxruntime-web";

const require = createRequire(import.meta.url);
const ortNode = require("onnxruntime-node");
const args = process.argv.slice(2);
const option = (name, fallback) => {
  const at = args.indexOf(name);
  return at >= 0 ? Number(args.splice(at, 2)[1]) : fallback;
};
const rounds = option("--rounds", 5);
const reps = option("--reps", 4);
const warmupMs = option("--warmup-ms", 3000);
const [weights, onnxFile] = args;
if (!weights || !onnxFile) throw new Error("usage: onnx.mjs MODEL.safetensors MODEL.onnx");

await init({ module_or_path: await readFile(new URL(import.meta.resolve("dpwm/dpwm_bg.wasm"))) });
const model = WorldModel.fromBytes(await readFile(weights));
const { obsSpace, actionSpace } = model.info;
const onnx = await readFile(onnxFile);
ortWeb.env.wasm.numThreads = 1;
const web = await ortWeb.InferenceSession.create(onnx, { executionProviders: ["wasm"] });
const node = await ortNode.InferenceSession.create(onnx, { intraOpNumThreads: 1, interOpNumThreads: 1 });

/** `f` called for `warmupMs` (wasm tiers up). */
async function warmUp(f) {
  const until = performance.now() + warmupMs;
  while (performance.now() < until) await f();
}

/** Per function, the median and range of its timed calls over `rounds` rounds that take the
 * functions in turn: 5 untimed calls (its weights back in cache), then `reps` timed ones. */
async function timeInTurn(fs) {
  const times = fs.map(() => []);
  for (let r = 0; r < rounds; r++) {
    for (const [i, f] of fs.entries()) {
      for (let c = 0; c < 5 + reps; c++) {
        const start = performance.now();
        await f();
        if (c >= 5) times[i].push(performance.now() - start);
      }
    }
  }
  return times.map((t) => {
    t.sort((a, b) => a - b);
    return { median: t[t.length >> 1], min: t[0], max: t[t.length - 1] };
  });
}

const fmt = ({ median, min, max }) => `${median.toFixed(2)} (${min.toFixed(1)}–${max.toFixed(1)})`;
const obs = Float32Array.from({ length: obsSpace.dim }, (_, i) => Math.cos(i));
console.log("| K | dpwm wasm | onnxruntime-web wasm | onnxruntime-node | dpwm / ort-web | dpwm / ort-node | max diff |");
console.log("|---:|---:|---:|---:|---:|---:|---:|");
for (const k of [1, 16, 100, 200, 400]) {
  const actions = Float32Array.from({ length: k * actionSpace.dim }, (_, i) => Math.sin(i));
  const feeds = (ort) => ({
    obs: new ort.Tensor("float32", obs, [1, obsSpace.dim]),
    actions: new ort.Tensor("float32", actions, [1, k, actionSpace.dim]),
  });
  const ours = model.predict(obs, actions);
  let diff = 0;
  for (const ort of [ortWeb, ortNode]) {
    const session = ort === ortWeb ? web : node;
    const out = (await session.run(feeds(ort))).next.data;
    for (let i = 0; i < ours.length; i++) diff = Math.max(diff, Math.abs(out[i] - ours[i]));
  }
  const calls = [
    () => model.predict(obs, actions),
    () => web.run(feeds(ortWeb)),
    () => node.run(feeds(ortNode)),
  ];
  for (const f of calls) await warmUp(f);
  const [a, w, n] = await timeInTurn(calls);
  const ratio = (x, y) => (x.median / y.median).toFixed(2);
  console.log(`| ${k} | ${fmt(a)} | ${fmt(w)} | ${fmt(n)} | ${ratio(a, w)} | ${ratio(a, n)} | ${diff.toExponential(1)} |`);
}
model.free();
