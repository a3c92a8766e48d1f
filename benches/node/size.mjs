// What the module costs before it predicts, for builds of the npm package side by side
// (docs/benchmarks.md): its size, gzipped size (level 9, what a server sends), and the medians of
// `WebAssembly.compile` and of instantiating it (`initSync` of a fresh copy of the glue), calls
// alternating between packages.
//   node benches/node/size.mjs [--reps N] PKG...
import { readFile } from "node:fs/promises";
import { resolve } from "node:path";
import { pathToFileURL } from "node:url";
import { gzipSync } from "node:zlib";

const args = process.argv.slice(2);
const at = args.indexOf("--reps");
const reps = at >= 0 ? Number(args.splice(at, 2)[1]) : 21;
const pkgs = await Promise.all(args.map(async (dir) => ({
  dir,
  bytes: await readFile(resolve(dir, "dpwm_bg.wasm")),
  glue: pathToFileURL(resolve(dir, "dpwm.js")),
  compile: [],
  instantiate: [],
})));
for (let i = 0; i < reps; i++) {
  for (const p of pkgs) {
    let t = performance.now();
    const module = await WebAssembly.compile(p.bytes);
    p.compile.push(performance.now() - t);
    const { initSync } = await import(`${p.glue}?copy=${i}`);
    t = performance.now();
    initSync({ module });
    p.instantiate.push(performance.now() - t);
  }
}
const median = (x) => x.sort((a, b) => a - b)[x.length >> 1];
console.log("| package | bytes | gzip -9 bytes | compile ms | instantiate ms |\n|---|---:|---:|---:|---:|");
for (const p of pkgs) {
  const gz = gzipSync(p.bytes, { level: 9 }).length;
  console.log(`| ${p.dir} | ${p.bytes.length} | ${gz} | ${median(p.compile).toFixed(1)} | ${median(p.instantiate).toFixed(2)} |`);
}
