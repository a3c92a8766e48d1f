// Decisions per second of MPC over DPWM in the planning page (www/planning/) on the page's
// thread and on 1, 2 and 4 Web Workers, in headless Chromium, rounds alternating; the episodes
// must agree (the pooled decisions are the one-thread ones). docs/planning.md's numbers:
//   cd tests/browser && CHROMIUM=$(bash ../../scripts/setup.sh browser) node bench-workers.mjs [STEPS] [ROUNDS] [VARIANT...]
// VARIANT: a `?numerics=` value of the page (`fast`, its default, or `exact`) or more of its
// query (`samples=64`, `numerics=exact&samples=64`), the variants alternating in each round;
// WORKERS=2 (a comma list) for fewer pools than the page's thread, 1, 2 and 4 Web Workers.
import { open } from "./serve.mjs";

const [steps = 60, rounds = 2] = process.argv.slice(2, 4).map(Number);
const variants = (process.argv.length > 4 ? process.argv.slice(4) : ["fast"]).map((v) => (v.includes("=") ? v : `numerics=${v}`));
const pools = (process.env.WORKERS ?? "0,1,2,4").split(",").map(Number);
const { browser, url, close } = await open(8185, "planning/");
console.log("| round | variant | workers | decisions/s | return after STEPS steps | torso x |\n|---:|---|---:|---:|---:|---:|".replace("STEPS", steps));
for (let round = 1; round <= rounds; round++) {
  for (const [variant, workers] of variants.flatMap((v) => pools.map((w) => [v, w]))) {
    const page = await browser.newPage();
    await page.goto(`${url}?workers=${workers}&steps=${steps}&${variant}`);
    await page.waitForSelector("body[data-ready]", { timeout: 120_000 });
    await page.waitForFunction((n) => window.planning.episode().t >= n, steps, { timeout: 600_000 });
    const r = await page.evaluate(() => {
      const e = window.planning.episode();
      return { rate: e.decisionsPerSecond, ret: e.ret, x: window.planning.cheetah.state()[0] };
    });
    console.log(`| ${round} | ${variant} | ${workers} | ${r.rate.toFixed(2)} | ${r.ret.toFixed(3)} | ${r.x.toFixed(4)} |`);
    await page.close();
  }
}
await close();
