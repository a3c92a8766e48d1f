// Adds `wasmFile()` to wasm-bindgen's glue (scripts/build-pkg.sh): the relaxed-SIMD module
// (dpwm_relaxed_bg.wasm) where the engine validates relaxed SIMD, the simd128 one elsewhere, and
// makes it what init() fetches by default. Fails if the glue's shape changed.
//   node scripts/pkg-wasm-file.mjs pkg/dpwm.js pkg/dpwm.d.ts
import { readFileSync, renameSync, writeFileSync } from "node:fs";

const [jsPath, tsPath] = process.argv.slice(2);
const doc = `/**
 * The module for this engine: \`dpwm_relaxed_bg.wasm\` where it validates wasm's relaxed SIMD
 * (fast numerics then multiply-add in one instruction), \`dpwm_bg.wasm\` elsewhere. \`init()\`
 * fetches it; hand its bytes to \`init\` where there is no fetch (Node).
 */`;
// A function of one f32x4.relaxed_madd (0xfd 0x105) on its three v128 parameters.
const probe = [0, 97, 115, 109, 1, 0, 0, 0, 1, 8, 1, 96, 3, 123, 123, 123, 1, 123, 3, 2, 1, 0, 10, 13, 1, 11, 0, 32, 0, 32, 1, 32, 2, 253, 133, 2, 11];
const byDefault = "module_or_path = new URL('dpwm_bg.wasm', import.meta.url);";

const write = (path, text) => {
  writeFileSync(path + ".tmp", text);
  renameSync(path + ".tmp", path);
};
const js = readFileSync(jsPath, "utf8");
if (js.split(byDefault).length !== 2) throw new Error(`pkg-wasm-file.mjs: ${byDefault} not found once in ${jsPath}`);
write(
  jsPath,
  js.replace(byDefault, "module_or_path = new URL(wasmFile(), import.meta.url);") +
    `
const RELAXED_SIMD_PROBE = new Uint8Array([${probe.join(", ")}]);

${doc.replace(" */", ' * @returns {"dpwm_bg.wasm" | "dpwm_relaxed_bg.wasm"}\n */')}
export function wasmFile() {
    return WebAssembly.validate(RELAXED_SIMD_PROBE) ? "dpwm_relaxed_bg.wasm" : "dpwm_bg.wasm";
}
`,
);
write(tsPath, readFileSync(tsPath, "utf8") + `\n${doc}\nexport function wasmFile(): "dpwm_bg.wasm" | "dpwm_relaxed_bg.wasm";\n`);
