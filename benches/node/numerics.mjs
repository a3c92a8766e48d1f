// What exact numerics cost in wasm (docs/numerics.md), the half of `cargo bench -p dpwm --bench
// numerics` that runs the npm package in Node on the same files: per model and K, the median ms
// of one `predict` with `numerics` "fast" and "exact", in alternating rounds, and the ratio.
//   node benches/node/numerics.mjs [--pkg DIR] [--rounds N] MODEL.safetensors...
import { readFile } from "node:fs/promises";
import { resolve } from "node:path";
import { pathToFileURL } from "node:url";

const args = process.argv.slice(2);
const option = (name, fallback) => {
  const at = args.indexOf(name);
  return at >= 0 ? args.splice(at, 2)[1] : fallback;
};
const pkg = option("--pkg", new URL("../../pkg", import.meta.url).pathname);
const rounds = Number(option("--rounds", 9));
const { default: init, WorldModel } = await import(pathToFileURL(resolve(pkg, "dpwm.js")));
await init({ module_or_path: await readFile(resolve(pkg, "dpwm_bg.wasm")) });

const median = (v) => v.sort((a, b) => a - b)[v.length >> 1];
console.log("| model | K | fast ms | exact ms | exact / fast |");
console.log("|---|---:|---:|---:|---:|");
for (const file of args) {
  const bytes = await readFile(file);
  const fast = WorldModel.fromBytes(bytes);
  const exact = WorldModel.fromBytes(bytes);
  exact.setNumerics("exact");
  const { obsSpace, actionSpace, kind } = fast.info;
  const obs = obsSpace.type === "state" ? new Float32Array(obsSpace.dim).fill(0.15) : new Uint8Array(fast.info.frames * obsSpace.height * obsSpace.width * 3).fill(40);
  const name = `${file.split("/").pop()} (${kind})`;
  for (const k of [1, 16, 100]) {
    const a =
      actionSpace.type === "discrete"
        ? Uint8Array.from({ length: k }, (_, i) => i % actionSpace.n)
        : Float32Array.from({ length: k * actionSpace.dim }, (_, i) => Math.sin(i));
    const call = (m) => {
      const t = performance.now();
      m.predict(obs, a);
      return performance.now() - t;
    };
    // Warm-up (Node tiers wasm up after many calls), then one call of each per round, alternating.
    const until = performance.now() + (rounds > 1 ? 1500 : 0);
    while (performance.now() < until) (call(fast), call(exact));
    const f = [], e = [];
    for (let r = 0; r < rounds; r++) {
      if (r % 2) e.push(call(exact)), f.push(call(fast));
      else f.push(call(fast)), e.push(call(exact));
    }
    const [mf, me] = [median(f), median(e)];
    console.log(`| ${name} | ${k} | ${mf.toFixed(3)} | ${me.toFixed(3)} | ${(me / mf).toFixed(2)} |`);
  }
  fast.free();
  exact.free();
}
