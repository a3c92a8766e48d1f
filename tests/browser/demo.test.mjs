// The Pong demo (www/, served as `make demo` serves it) in headless Chromium: the page loads
// the model, its pixel MSE and Pong's object metrics at t = 1, 16 and 100 equal the native
// prediction's (www/assets/episode.json, written by `dpwm episode`), and a broken weights file
// gives a clear message; and in exact mode the package in the page gives the native exact
// outputs' bits for every golden fixture (tests/golden/). Saves screenshots (target/browser/demo-t{1,16,100}.png, demo.png,
// demo-play.png after 3 s of re-anchored play holding ↑, demo-autoplay-t{10,25,50,100,200,400}.png
// of autoplay, where the imagined ball must keep moving for 100 steps in a row) and reports the
// predicted frames per second.
// Needs Debian's /usr/bin/chromium (or $CHROMIUM) and www/pkg (`make www/pkg`).
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { mkdirSync, readFileSync } from "node:fs";
import { open as serve } from "./serve.mjs";
import { NAMES } from "../node/fixtures.mjs";

const root = new URL("../../", import.meta.url);
const www = new URL("www/", root);
const port = Number(process.env.DEMO_TEST_PORT ?? 8181);
const url = `http://127.0.0.1:${port}/`;
const episode = JSON.parse(readFileSync(new URL("assets/episode.json", www), "utf8"));
const shots = new URL("target/browser/", root);

let browser, close;
before(async () => ({ browser, close } = await serve(port)));
after(async () => close?.());

async function open(page) {
  const errors = [];
  page.on("pageerror", (e) => errors.push(e.message));
  await page.goto(url);
  await page.waitForSelector("body[data-ready]", { timeout: 120_000 });
  return errors;
}

test("the page predicts like native at t = 1, 16 and 100: pixel MSE and Pong's objects", async (t) => {
  const page = await browser.newPage();
  const errors = await open(page);
  assert.equal(await page.getAttribute("body", "data-ready"), "true", await page.textContent("#status"));
  mkdirSync(shots, { recursive: true });
  for (const step of [1, 16, 100]) {
    await page.evaluate((s) => {
      const slider = document.getElementById("t");
      slider.value = String(s);
      slider.dispatchEvent(new Event("input"));
    }, step);
    await page.waitForSelector(`body[data-shown-t="${step}"]`);
    const mse = Number(await page.getAttribute("#mse", "data-value"));
    const native = episode.native_mse[step - 1];
    t.diagnostic(`t=${step}: page MSE ${mse.toExponential(4)}, native ${native.toExponential(4)}, copy o_0 ${episode.copy_mse[step - 1].toExponential(4)}`);
    // The package predicts in exact mode and `dpwm episode` scored it so (docs/numerics.md):
    // the same frame bytes, so the same MSE and objects, to the last bit.
    assert.equal(mse, native, `t=${step}: page ${mse} vs native ${native}`);
    const objects = JSON.parse(await page.getAttribute("body", "data-objects"));
    const expected = episode.objects[step - 1];
    t.diagnostic(`t=${step}: page objects ${JSON.stringify(objects)}, native ${JSON.stringify(expected)}`);
    // (episode.json writes each f32 in its shortest form; Math.fround gives back its bits.)
    const f32 = Object.fromEntries(Object.entries(expected).map(([k, v]) => [k, v === null ? null : Math.fround(v)]));
    assert.deepEqual(objects, f32, `t=${step}: the page's objects`);
    await page.screenshot({ path: new URL(`demo-t${step}.png`, shots).pathname, fullPage: true });
  }
  await page.screenshot({ path: new URL("demo.png", shots).pathname, fullPage: true });

  // Replay: frames per second while playing.
  await page.click("#play");
  await page.waitForTimeout(3000);
  // The predictions run as back-to-back tasks; the page must still paint between them.
  const paints = await page.evaluate(() => new Promise((done) => {
    let n = 0;
    const until = performance.now() + 1000;
    const count = () => (++n, performance.now() < until ? requestAnimationFrame(count) : done(n));
    requestAnimationFrame(count);
  }));
  const fps = Number(await page.textContent("#fps"));
  const ms = Number(await page.textContent("#ms"));
  await page.click("#play");
  // Play mode: hold "up" and let the model imagine.
  await page.click("#game-toggle");
  await page.keyboard.down("ArrowUp");
  await page.waitForTimeout(3000);
  await page.keyboard.up("ArrowUp");
  await page.click("#game-toggle");
  await page.waitForTimeout(100);
  const gameFps = Number(await page.textContent("#game-fps"));
  const steps = Number(await page.textContent("#game-t"));
  await page.screenshot({ path: new URL("demo-play.png", shots).pathname, fullPage: true });
  // The default mode re-anchors every 64 steps, or after 16 where the ball is in flight
  // (docs/results.md), and says so; the one-pass mode still runs.
  const anchors = Number(await page.getAttribute("body", "data-game-anchors"));
  assert.match(await page.textContent("#game-running"), /re-anchored every 64 steps, or after 16 with the ball in flight/);
  assert.ok(anchors >= Math.floor((steps - 1) / 64) && anchors <= Math.floor((steps - 1) / 16), `${anchors} anchors after ${steps} steps`);
  await page.selectOption("#game-mode", "once");
  assert.match(await page.textContent("#game-running"), /one pass from the real o₀/);
  await page.click("#game-toggle");
  await page.waitForTimeout(500);
  await page.click("#game-toggle");
  assert.ok(Number(await page.textContent("#game-t")) > 0);
  assert.equal(await page.getAttribute("body", "data-game-anchors"), "0");
  // Autoplay: the paddle chases the imagined ball (dpwm::objects::chase) in the default mode
  // (re-anchored every 64 steps, or after 16 where the ball is in flight, the ball drawn whole).
  // Over 400 steps the ball must be drawn and moving, step after step, for 100 steps in a row
  // (issue 42; 27 with the rule before, docs/results.md).
  await page.selectOption("#game-mode", "anchor");
  await page.check("#game-auto");
  await page.click("#game-reset");
  await page.click("#game-toggle");
  for (const at of [10, 25, 50, 100, 200, 400]) {
    await page.waitForFunction((n) => Number(document.getElementById("game-t").textContent) >= n, at, { timeout: 60_000 });
    await page.click("#game-toggle"); // paused for the picture (its step is on it)
    await page.locator("#game").screenshot({ path: new URL(`demo-autoplay-t${at}.png`, shots).pathname });
    await page.click("#game-toggle");
  }
  await page.click("#game-toggle");
  const longest = Number(await page.getAttribute("body", "data-game-ball-longest"));
  const flat = Number(await page.getAttribute("body", "data-game-ball-flat"));
  t.diagnostic(`autoplay: ${await page.textContent("#game-t")} steps, the ball ${await page.textContent("#game-ball")}; moving for ${longest} steps in a row at most, ${flat} along one row`);
  assert.ok(longest >= 100, `the imagined ball moved for ${longest} steps in a row at most`);
  t.diagnostic(`replay ${fps.toFixed(1)} predicted frames/s (last prediction ${ms} ms; ${paints} paints in 1 s); play mode ${gameFps.toFixed(1)} frames/s over ${steps} steps`);
  assert.ok(fps > 0 && gameFps > 0 && steps > 0);
  assert.ok(paints >= 10, `the page painted ${paints} times in 1 s while replaying`);
  assert.deepEqual(errors, []);
  await page.close();
});

test("exact mode: Chromium gives the native exact outputs' bits for every golden fixture", async () => {
  const page = await browser.newPage();
  const errors = await open(page);
  // The fixtures and the check beside the page: tests/golden/ as /golden/, tests/node/exact.mjs.
  const file = (path) => readFileSync(new URL(path, root));
  await page.route("**/golden/*", (route) =>
    route.fulfill({ body: file(`tests/golden/${new URL(route.request().url()).pathname.split("/").pop()}`) }),
  );
  await page.route("**/exact.mjs", (route) =>
    route.fulfill({ body: file("tests/node/exact.mjs"), contentType: "text/javascript" }),
  );
  const diffs = await page.evaluate(async (names) => {
    const { default: init, WorldModel } = await import("/pkg/dpwm.js");
    await init();
    const { exactOutputs, firstBitDifference, parseSafetensors } = await import("/exact.mjs");
    const get = async (f) => new Uint8Array(await (await fetch(`/golden/${f}`)).arrayBuffer());
    const out = {};
    for (const name of names) {
      const [weights, io, exact] = await Promise.all(["", ".io", ".exact"].map((s) => get(`${name}${s}.safetensors`)));
      out[name] = firstBitDifference(parseSafetensors(exact), exactOutputs(WorldModel, weights, parseSafetensors(io)));
    }
    return out;
  }, NAMES);
  assert.deepEqual(diffs, Object.fromEntries(NAMES.map((n) => [n, null])));
  assert.deepEqual(errors, []);
  await page.close();
});

test("a broken weights file gives a clear message", async () => {
  const page = await browser.newPage();
  const weights = readFileSync(new URL("assets/pong.safetensors", www));
  await page.route("**/assets/pong.safetensors", (route) =>
    route.fulfill({ status: 200, body: weights.subarray(0, 5000), contentType: "application/octet-stream" }),
  );
  await open(page);
  assert.equal(await page.getAttribute("body", "data-ready"), "error");
  assert.match(await page.textContent("#status"), /Could not load the model: weights file: .*truncated/);
  await page.close();
});
