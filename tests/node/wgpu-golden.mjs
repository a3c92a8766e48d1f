// The fixtures trainer/tests/wgpu.rs writes (weights trained on burn's wgpu backend, outputs
// computed natively on flex), recomputed by the npm package in Node under the golden rules:
//   node tests/node/wgpu-golden.mjs target/wgpu-golden      (make test-wgpu runs it)
import { pathToFileURL } from "node:url";
import { existsSync } from "node:fs";
import { WorldModel } from "./setup.mjs";
import { checkFixture, fixture } from "./fixtures.mjs";

// Trained weights are larger than the golden fixtures' fresh ones, and so are the rounding
// differences between native and wasm: 0.8–1.6e-6 measured on these (docs/gpu.md), for weights
// trained on flex as on wgpu. Until exact mode (issue 27), trained fixtures are held to 4e-6.
const TRAINED = 4e-6;
const NAMES = ["wgpu-state-dpwm", "flex-state-dpwm", "wgpu-pixel-dpwm", "flex-pixel-dpwm"];
const arg = process.argv[2];
if (!arg) {
  console.error("usage: node tests/node/wgpu-golden.mjs DIR (the fixtures of trainer/tests/wgpu.rs)");
  process.exit(2);
}
const dir = pathToFileURL(arg.endsWith("/") ? arg : `${arg}/`);
for (const name of NAMES) {
  if (!existsSync(new URL(`${name}.io.safetensors`, dir))) {
    console.error(`${arg} has no fixture ${name}: run the wgpu test first (make test-wgpu)`);
    process.exit(1);
  }
  try {
    const { worst, flips } = checkFixture(WorldModel, name, await fixture(name, dir), () => TRAINED);
    console.log(`${name}: Node reproduces the native outputs (max scaled |Δ| ${worst.toExponential(2)}, frame bytes flipped at a rounding edge ${flips})`);
  } catch (e) {
    console.error(`${name}: ${e.message}`);
    process.exitCode = 1;
  }
}
