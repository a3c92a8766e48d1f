// The planning page (www/planning/, served as `make demo` serves it) in headless Chromium: MuJoCo's
// wasm build and the package load, MPC over DPWM chooses the actions, the cheetah runs forward
// and the page shows its numbers. Saves target/browser/planning.png (and planning-start.png).
// Needs www/pkg, www/assets/planning and www/planning/node_modules (`make demo` makes them).
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { mkdirSync } from "node:fs";
import { open as serve } from "./serve.mjs";

const root = new URL("../../", import.meta.url);
const port = Number(process.env.PLANNING_TEST_PORT ?? 8182);
const url = `http://127.0.0.1:${port}/planning/`;
const shots = new URL("target/browser/", root);

let browser, close;
before(async () => ({ browser, close } = await serve(port, "planning/")));
after(async () => close?.());

/** The page at `query`, its state after `steps` steps: time, return, decisions/s, torso x. */
async function stateAfter(query, steps) {
  const page = await browser.newPage();
  const errors = [];
  page.on("pageerror", (e) => errors.push(e.message));
  await page.goto(url + query);
  await page.waitForSelector("body[data-ready]", { timeout: 120_000 });
  await page.waitForFunction((n) => window.planning.episode().t >= n, steps, { timeout: 240_000 });
  const s = await page.evaluate(() => {
    const e = window.planning.episode();
    return { t: e.t, ret: e.ret, rate: e.decisionsPerSecond, x: window.planning.cheetah.state()[0], workers: window.planning.workers() };
  });
  await page.close();
  assert.deepEqual(errors, []);
  return s;
}

test("plans predicted on 2 Web Workers give the page's one-thread decisions, bit for bit", async (t) => {
  const one = await stateAfter("?workers=0&steps=20", 20);
  const two = await stateAfter("?workers=2&steps=20", 20);
  t.diagnostic(`20 steps: ${one.rate.toFixed(2)} decisions/s on the page's thread, ${two.rate.toFixed(2)} on 2 workers`);
  assert.equal(two.workers, 2);
  assert.deepEqual([one.t, two.t], [20, 20]);
  assert.equal(two.ret, one.ret);
  assert.equal(two.x, one.x);
});

test("MPC over DPWM drives MuJoCo's cheetah forward in the page, and the page says how fast", async (t) => {
  const page = await browser.newPage({ viewport: { width: 1000, height: 700 } });
  const errors = [];
  page.on("pageerror", (e) => errors.push(e.message));
  await page.goto(url);
  await page.waitForSelector("body[data-ready]", { timeout: 120_000 });
  assert.equal(await page.getAttribute("body", "data-ready"), "true", await page.textContent("#status"));
  assert.equal(await page.inputValue("#mode"), "dpwm");
  mkdirSync(shots, { recursive: true });
  const x0 = await page.evaluate(() => window.planning.cheetah.state()[0]);
  await page.waitForFunction(() => window.planning.episode().t >= 5, null, { timeout: 60_000 });
  await page.screenshot({ path: new URL("planning-start.png", shots).pathname });
  await page.waitForFunction(() => window.planning.episode().t >= 120, null, { timeout: 240_000 });
  await page.screenshot({ path: new URL("planning.png", shots).pathname });
  const s = await page.evaluate(() => {
    const e = window.planning.episode();
    return { t: e.t, ret: e.ret, rate: e.decisionsPerSecond, x: window.planning.cheetah.state()[0] };
  });
  const shown = {
    step: Number(await page.textContent("#step")),
    ret: Number(await page.textContent("#return")),
    rate: Number(await page.textContent("#rate")),
    pace: await page.textContent("#pace"),
  };
  t.diagnostic(`after ${s.t} steps: return ${s.ret.toFixed(1)}, Δx ${(s.x - x0).toFixed(2)} m, ${s.rate.toFixed(2)} decisions/s; page: ${JSON.stringify(shown)}`);
  assert.ok(s.x - x0 > 1, `the cheetah moved ${s.x - x0} m`);
  assert.ok(s.ret > 5, `return ${s.ret}`);
  assert.ok(shown.step >= 120 && shown.ret > 5 && shown.rate > 0, JSON.stringify(shown));
  assert.match(shown.pace, /slower than real time/);
  assert.deepEqual(errors, []);
});
