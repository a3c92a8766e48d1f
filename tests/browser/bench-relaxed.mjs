// The two modules of the package side by side in one page of headless Chromium: dpwm_bg.wasm
// (simd128) and dpwm_relaxed_bg.wasm (relaxed SIMD: fast numerics multiply-add in one
// instruction), each its own instance, calls alternating; median ms per call and relaxed / simd128
// (docs/benchmarks.md). Needs www/pkg (make www/pkg):
//   cd tests/browser && CHROMIUM=$(bash ../../scripts/setup.sh browser) node bench-relaxed.mjs [REPS] [WEIGHTS]
import { readFile } from "node:fs/promises";
import { open } from "./serve.mjs";

const [reps = 41, weights = "../../docs/results/weights/cheetah-run/random/dpwm-recipe.safetensors"] = process.argv.slice(2);
const bytes = (await readFile(weights)).toString("base64");
const { browser, url, close } = await open(8186);
const page = await browser.newPage();
await page.goto(url);
const rows = await page.evaluate(
  async ({ bytes, reps, numerics }) => {
    const weights = Uint8Array.from(atob(bytes), (c) => c.charCodeAt(0));
    const load = async (file) => {
      const m = await import(`/pkg/dpwm.js?${file}`);
      await m.default({ module_or_path: `/pkg/${file}` });
      const model = m.WorldModel.fromBytes(weights);
      model.setNumerics(numerics);
      return { model, relaxed: m.relaxedSimd(), picked: m.wasmFile() };
    };
    const [A, B] = [await load("dpwm_bg.wasm"), await load("dpwm_relaxed_bg.wasm")];
    if (A.relaxed || !B.relaxed) throw new Error("the modules are not the two builds");
    const { obsSpace, actionSpace } = A.model.info;
    const obs = Float32Array.from({ length: obsSpace.dim }, (_, i) => Math.cos(i));
    const median = (x) => x.sort((p, q) => p - q)[x.length >> 1];
    const out = [`engine picks ${A.picked}`];
    for (const k of [1, 16, 100]) {
      const actions = Float32Array.from({ length: k * actionSpace.dim }, (_, i) => Math.sin(i));
      const f = (m) => m.model.predict(obs, actions);
      const scale = Math.max(...f(A).map(Math.abs));
      const gap = Math.max(...f(A).map((v, i) => Math.abs(v - f(B)[i]))) / scale;
      const until = performance.now() + 5000;
      while (performance.now() < until) (f(A), f(B));
      const [ta, tb] = [[], []];
      // Ten calls per sample: the page's clock ticks in 0.1 ms.
      const time = (m) => {
        const t = performance.now();
        for (let j = 0; j < 10; j++) f(m);
        return (performance.now() - t) / 10;
      };
      for (let i = 0; i < reps; i++) (ta.push(time(A)), tb.push(time(B)));
      const [ma, mb] = [median(ta), median(tb)];
      out.push(`| predict K=${k} | ${ma.toFixed(3)} | ${mb.toFixed(3)} | ${(mb / ma).toFixed(2)} | ${gap.toExponential(1)} |`);
    }
    return out;
  },
  { bytes, reps: Number(reps), numerics: "fast" },
);
console.log(`${rows[0]}; fast numerics, ${weights}`);
console.log("| call | simd128 ms | relaxed ms | relaxed / simd128 | max scaled |Δ| |\n|---|---:|---:|---:|---:|");
for (const r of rows.slice(1)) console.log(r);
await close();
