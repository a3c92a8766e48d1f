// Whole episodes of the planning page (www/planning/) in headless Chromium at its defaults (MPC
// over DPWM, one Web Worker per core, fast numerics): the return, the distance run and the
// decisions per second of each, one page per seed. docs/planning.md's numbers:
//   cd tests/browser && CHROMIUM=$(bash ../../scripts/setup.sh browser) node bench-episodes.mjs [EPISODES] [QUERY]
// QUERY: more of the page's options, e.g. `numerics=exact&workers=0`; FIRST_SEED=N starts at seed N.
import { open } from "./serve.mjs";

const episodes = Number(process.argv[2] ?? 3), first = Number(process.env.FIRST_SEED ?? 0);
const extra = process.argv[3] ? `&${process.argv[3]}` : "";
const { browser, url, close } = await open(8186, "planning/");
console.log("| seed | return | torso x (m) | decisions/s | workers |\n|---:|---:|---:|---:|---:|");
const returns = [];
for (let seed = first; seed < first + episodes; seed++) {
  const page = await browser.newPage();
  await page.goto(`${url}?seed=${seed}${extra}`);
  await page.waitForSelector("body[data-ready]", { timeout: 120_000 });
  await page.waitForFunction(() => window.planning.episode().t >= 1000, null, { timeout: 1_800_000, polling: 1000 });
  const r = await page.evaluate(() => {
    const e = window.planning.episode();
    return { ret: e.ret, rate: e.decisionsPerSecond, x: window.planning.cheetah.state()[0], workers: window.planning.workers() };
  });
  returns.push(r.ret);
  console.log(`| ${seed} | ${r.ret.toFixed(1)} | ${r.x.toFixed(1)} | ${r.rate.toFixed(2)} | ${r.workers} |`);
  await page.close();
}
const mean = returns.reduce((a, b) => a + b, 0) / returns.length;
const sd = Math.sqrt(returns.reduce((a, b) => a + (b - mean) ** 2, 0) / Math.max(1, returns.length - 1));
console.log(`\nreturn ${mean.toFixed(1)} ± ${sd.toFixed(1)} over ${returns.length} episodes`);
await close();
