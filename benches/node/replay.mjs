// The Pong page's replay (www/app.js) through the package, two ways in turn: each frame t by
// `predictEncoded(o_0, a_{0:t})` (φ over t steps each time) and by `predictCoded(o_0, codes, t)`
// (φ's codes of every prefix from one `encodeActions` pass): ms per frame over the episode's
// t = 1, 1 + STRIDE, …, and encodeActions' own time (docs/benchmarks.md):
//   node benches/node/replay.mjs [--rounds N] [--stride S] [PKG]
// The episode and model are the page's (www/assets/); `--rounds 1 --stride 100` is the smoke run.
import { readFile } from "node:fs/promises";
import { resolve } from "node:path";
import { pathToFileURL } from "node:url";
import { gunzipSync } from "node:zlib";

const args = process.argv.slice(2);
const option = (name, fallback) => {
  const at = args.indexOf(name);
  return at >= 0 ? Number(args.splice(at, 2)[1]) : fallback;
};
const [rounds, stride] = [option("--rounds", 3), option("--stride", 4)];
const dir = resolve(args[0] ?? new URL("../../pkg", import.meta.url).pathname);
const assets = new URL("../../www/assets/", import.meta.url);
const m = await import(pathToFileURL(resolve(dir, "dpwm.js")).href);
await m.default({ module_or_path: await readFile(resolve(dir, "dpwm_bg.wasm")) });
const model = m.WorldModel.fromBytes(await readFile(new URL("pong.safetensors", assets)));
const episode = JSON.parse(await readFile(new URL("episode.json", assets), "utf8"));
const frames = gunzipSync(await readFile(new URL("frames.rgb.gz", assets)));
const n = episode.height * episode.width * 3, reads = model.info.frames;
const before = episode.before ?? 0;
const s0 = model.encode(frames.subarray((before + 1 - reads) * n, (before + 1) * n));
const actions = Uint8Array.from(episode.actions);
let t0 = performance.now();
const codes = model.encodeActions(actions);
const encodeMs = performance.now() - t0;
const ways = {
  predictEncoded: (t) => model.predictEncoded(s0, actions.subarray(0, t)),
  predictCoded: (t) => model.predictCoded(s0, codes, t),
};
console.log(`| round | way | ms per frame (t = 1..${actions.length}, every ${stride}) | frames/s |\n|---:|---|---:|---:|`);
for (let round = 1; round <= rounds; round++) {
  for (const [name, predict] of Object.entries(ways)) {
    let count = 0;
    t0 = performance.now();
    for (let t = 1; t <= actions.length; t += stride, count++) predict(t);
    const ms = (performance.now() - t0) / count;
    console.log(`| ${round} | \`${name}\` | ${ms.toFixed(2)} | ${(1000 / ms).toFixed(1)} |`);
  }
}
console.log(`\nencodeActions of the ${actions.length} steps: ${encodeMs.toFixed(1)} ms (once per episode)`);
