// Two builds of the npm package side by side in one Node process, calls alternating, so a noisy
// machine slows both alike (docs/benchmarks.md):
//   node benches/node/ab.mjs [--reps N] [--warmup-ms MS] [--numerics fast|exact] PKG_A PKG_B [PONG.safetensors]
// A package is a directory, or DIR:FILE for another module of it (`pkg:dpwm_relaxed_bg.wasm`, which
// needs an engine with relaxed SIMD: Node ≥ 22, or Node 20 with --experimental-wasm-relaxed-simd).
// Prints, per call, the median ms of each package and B / A: for a Pong model (the default) one
// frame and a prefix trajectory, for a state model (e.g. target/bench/state-paper.safetensors)
// `predict` at K = 1, 16, 100, 200, 400, and for a model of a planning task (e.g.
// docs/results/weights/cheetah-run/planning/dpwm.safetensors) one planner decision at the
// defaults. `--reps 1 --warmup-ms 0` is the smoke run of `make bench-smoke`.
import { readFile } from "node:fs/promises";
import { resolve } from "node:path";
import { pathToFileURL } from "node:url";

const args = process.argv.slice(2);
const option = (name, fallback) => {
  const at = args.indexOf(name);
  return at >= 0 ? Number(args.splice(at, 2)[1]) : fallback;
};
const reps = option("--reps", 41);
const warmupMs = option("--warmup-ms", 3000);
const at = args.indexOf("--numerics");
const numerics = at >= 0 ? args.splice(at, 2)[1] : "exact";
const [pkgA, pkgB, weights = new URL("../../www/assets/pong.safetensors", import.meta.url).pathname] = args;
const bytes = await readFile(weights);
const load = async (pkg, which) => {
  const [dir, file = "dpwm_bg.wasm"] = pkg.split(":");
  // Its own instance of the module for each side, even for one directory.
  const m = await import(`${pathToFileURL(resolve(dir, "dpwm.js"))}?${which}`);
  await m.default({ module_or_path: await readFile(resolve(dir, file)) });
  const model = m.WorldModel.fromBytes(bytes);
  model.setNumerics(numerics);
  model.Planner = m.Planner;
  return model;
};
const [A, B] = [await load(pkgA, "a"), await load(pkgB, "b")];
const { obsSpace, actionSpace } = A.info;
const cases = {};
let [sA, sB] = [];
if (obsSpace.type === "pixels") {
  const frame = new Uint8Array(A.info.frames * obsSpace.height * obsSpace.width * 3).fill(40); // the frames it reads
  const actions = (k) => Uint8Array.from({ length: k }, (_, i) => i % 4);
  const [a16, a150, a70] = [actions(16), actions(150), actions(70)];
  [sA, sB] = [A.encode(frame), B.encode(frame)];
  cases["predict 1 frame, K=16"] = (m) => m.predict(frame, a16);
  cases["predictEncoded 1 frame, K=16"] = (m, s) => m.predictEncoded(s, a16);
  cases["predictEncoded 1 frame, K=150"] = (m, s) => m.predictEncoded(s, a150);
  cases["predictPrefixes 70 frames"] = (m) => m.predictPrefixes(frame, a70);
} else {
  const obs = Float32Array.from({ length: obsSpace.dim }, (_, i) => Math.cos(i));
  for (const k of [1, 16, 100, 200, 400]) {
    const actions = Float32Array.from({ length: k * actionSpace.dim }, (_, i) => Math.sin(i));
    cases[`predict K=${k}`] = (m) => m.predict(obs, actions);
  }
  if (["cheetah-run", "hopper-hop", "walker-run"].includes(A.info.env)) {
    const planners = new Map([A, B].map((m) => [m, new m.Planner(m, {})]));
    cases["Planner.decide, default settings"] = (m) => planners.get(m).decide(m, obs);
  }
}
const median = (x) => x.sort((p, q) => p - q)[x.length >> 1];
console.log(`${numerics} numerics\n| call | A ms (${pkgA}) | B ms (${pkgB}) | B / A |\n|---|---:|---:|---:|`);
for (const [name, f] of Object.entries(cases)) {
  const n = name.includes("Prefixes") ? Math.min(reps, 9) : reps;
  const until = performance.now() + warmupMs;
  while (performance.now() < until) (f(A, sA), f(B, sB));
  const [ta, tb] = [[], []];
  for (let i = 0; i < n; i++) {
    let t = performance.now();
    f(A, sA);
    ta.push(performance.now() - t);
    t = performance.now();
    f(B, sB);
    tb.push(performance.now() - t);
  }
  const [ma, mb] = [median(ta), median(tb)];
  console.log(`| ${name} | ${ma.toFixed(2)} | ${mb.toFixed(2)} | ${(mb / ma).toFixed(2)} |`);
}
