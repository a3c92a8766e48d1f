// Decisions per second of MPC over DPWM in the planning page (www/planning/) on the page's
// thread and on 1, 2 and 4 Web Workers, in headless Chromium, rounds alternating; the episodes
// must agree (the pooled decisions are the one-thread ones). docs/planning.md's numbers:
//   cd tests/browser && CHROMIUM=$(bash ../../scripts/setup.sh browser) node bench-workers.mjs [STEPS] [ROUNDS] [NUMERICS...]
// NUMERICS: the page's `?numerics=` values to alternate (default: fast, the page's default).
import { open } from "./serve.mjs";

const [steps = 60, rounds = 2] = process.argv.slice(2, 4).map(Number);
const numerics = process.argv.length > 4 ? process.argv.slice(4) : ["fast"];
const { browser, url, close } = await open(8185, "planning/");
console.log("| round | numerics | workers | decisions/s | return after STEPS steps | torso x |\n|---:|---|---:|---:|---:|---:|".replace("STEPS", steps));
for (let round = 1; round <= rounds; round++) {
  for (const [numeric, workers] of numerics.flatMap((n) => [0, 1, 2, 4].map((w) => [n, w]))) {
    const page = await browser.newPage();
    await page.goto(`${url}?workers=${workers}&steps=${steps}&numerics=${numeric}`);
    await page.waitForSelector("body[data-ready]", { timeout: 120_000 });
    await page.waitForFunction((n) => window.planning.episode().t >= n, steps, { timeout: 600_000 });
    const r = await page.evaluate(() => {
      const e = window.planning.episode();
      return { rate: e.decisionsPerSecond, ret: e.ret, x: window.planning.cheetah.state()[0] };
    });
    console.log(`| ${round} | ${numeric} | ${workers} | ${r.rate.toFixed(2)} | ${r.ret.toFixed(3)} | ${r.x.toFixed(4)} |`);
    await page.close();
  }
}
await close();
