// Every bad input becomes a JS Error that names the problem, and the model stays usable.
import { readFileSync } from "node:fs";
import { test } from "node:test";
import assert from "node:assert/strict";
import { WorldModel, compareObjects, locateObjects, chaseBall, ballInFlight } from "./setup.mjs";
import { fixture, scaledDiff } from "./fixtures.mjs";

const state = await fixture("state-dpwm");
const pixel = await fixture("pixel-dpwm");
const stateModel = WorldModel.fromBytes(state.weights);
const pixelModel = WorldModel.fromBytes(pixel.weights);
const obs = state.io.obs;
const a7 = state.io["actions.K7"];

/** `f` throws an Error whose message matches `pattern`. */
function rejects(f, pattern) {
  assert.throws(f, (e) => {
    assert.ok(e instanceof Error, `not an Error: ${e}`);
    assert.match(e.message, pattern);
    return true;
  });
}

test("weights files: truncated, foreign, empty", () => {
  const truncated = /weights file: not a readable safetensors file .*truncated/;
  rejects(() => WorldModel.fromBytes(state.weights.subarray(0, 1000)), truncated);
  rejects(() => WorldModel.fromBytes(state.weights.subarray(0, state.weights.length - 10)), truncated);
  rejects(() => WorldModel.fromBytes(new Uint8Array(0)), truncated);
  rejects(() => WorldModel.fromBytes(new TextEncoder().encode("not a model")), truncated);
  // A valid safetensors file that is not a model: the fixture's inputs and outputs.
  const io = new Uint8Array(readFileSync(new URL("../golden/state-dpwm.io.safetensors", import.meta.url)));
  rejects(() => WorldModel.fromBytes(io), /no 'dpwm' metadata: not a dpwm weights file/);
});

test("observations: wrong length, NaN, Inf, wrong type, frame values", () => {
  rejects(() => stateModel.predict(obs.subarray(1), a7), /observations: expected 18 values, got 17/);
  const nan = Float32Array.from(obs);
  nan[3] = NaN;
  rejects(() => stateModel.predict(nan, a7), /observations: value NaN at index 3 is not finite/);
  const inf = Float32Array.from(obs);
  inf[0] = -Infinity;
  rejects(() => stateModel.predict(inf, a7), /observations: value -inf at index 0 is not finite/);
  rejects(() => stateModel.predict([...obs], a7), /obs: expected a Float32Array \(states, or frames in \[0, 1\]\) or a Uint8Array \/ Uint8ClampedArray \(frames\), got an Array/);
  rejects(() => stateModel.predict(new Uint8Array(18), a7), /expected a Float32Array state of 18 values, got bytes/);
  rejects(() => pixelModel.predict(new Uint8Array(100), new Uint8Array([1])), /frames: expected one or more 160×160×3 frames \(or ×4 RGBA\) back to back, got 100 values/);
  const bright = new Float32Array(160 * 160 * 3).fill(2);
  rejects(() => pixelModel.predict(bright, new Uint8Array([1])), /frame value at index 0: expected a value in \[0, 1\], got 2/);
});

test("actions: empty, ragged, NaN, out of range, over the horizon limit, wrong type", () => {
  const multiple = (n) => new RegExp(`action sequence 0: expected a positive multiple of 6 values \\(K steps × 6\\), got ${n}`);
  rejects(() => stateModel.predict(obs, new Float32Array(0)), multiple(0));
  rejects(() => stateModel.predict(obs, new Float32Array(7 * 6 + 1)), multiple(43));
  const nan = Float32Array.from(a7);
  nan[5] = NaN;
  rejects(() => stateModel.predict(obs, nan), /action sequence 0: value NaN at index 5 is not finite/);
  const max = stateModel.info.maxHorizon;
  assert.equal(max, 1000);
  rejects(() => stateModel.predict(obs, new Float32Array((max + 1) * 6)), /horizon 1001 is outside the supported range 1..=1000/);
  rejects(() => stateModel.predict(obs, new Uint8Array(6)), /actions: expected a Float32Array of K × action_dim values for this model, got a Uint8Array/);
  const frame = pixel.io.obs;
  rejects(() => pixelModel.predict(frame, new Uint8Array([0, 1, 9])), /step 2: 9 is not a discrete action of this model \(0..4\)/);
  rejects(() => pixelModel.predict(frame, new Float32Array([0.5])), /step 0: 0.5 is not a discrete action/);
  rejects(() => pixelModel.predict(frame, "up"), /actions: expected a Uint8Array \(or Float32Array\) of K action indices for this model, got a string/);
  rejects(() => stateModel.predictBatch(obs, []), /action batch: expected at least one sequence, got 0/);
});

test("encoded observations: another model's, a freed one, not one, the wrong count", () => {
  const start = stateModel.encode(obs);
  const twin = WorldModel.fromBytes(state.weights); // the same file: its encodings fit
  assert.deepEqual(twin.predictEncoded(start, a7), stateModel.predict(obs, a7));
  const other = WorldModel.fromBytes(readFileSync(new URL("../golden/adm.safetensors", import.meta.url)));
  rejects(() => other.predictEncoded(other.encode(obs), a7.subarray(0, 7)), /action sequence 0: expected a positive multiple of 6/);
  rejects(() => other.predictEncoded(start, a7), /encoded by another model \(dpwm cheetah-run, seed 0, 0 steps, weights [0-9a-f]{16}\), not this one \(adm cheetah-run, seed \d+, 0 steps, weights [0-9a-f]{16}\)/);
  rejects(() => stateModel.predictEncoded(obs, a7), /EncodedObservation/);
  const two = stateModel.encode(Float32Array.from([...obs, ...obs]));
  rejects(() => stateModel.predictEncoded(two, [a7, a7, a7]), /observations: expected 1 \(shared\) or one per action sequence \(3\), got 2/);
  rejects(() => stateModel.encode(obs.subarray(1)), /observations: expected a positive multiple of 18 values, got 17/);
  start.free();
  const freed = /this object was freed \(free\(\) was called on it\): it cannot be used any more/;
  rejects(() => stateModel.predictEncoded(start, a7), freed);
  start.free(); // a second free() does nothing
  twin.free();
  rejects(() => twin.predict(obs, a7), freed);
  rejects(() => twin.info, freed);
  twin.free();
  other.free();
});

test("encoded actions: a model without prefix codes, another model's, k out of range", () => {
  rejects(() => stateModel.encodeActions(a7), /encodeActions needs a causal φ \(action_encoder.causal\)/);
  const adm = WorldModel.fromBytes(readFileSync(new URL("../golden/adm.safetensors", import.meta.url)));
  rejects(() => adm.encodeActions(a7.subarray(0, 4)), /encodeActions is for a DPWM with a causal φ; this model is adm/);
  adm.free();
  const recipe = WorldModel.fromBytes(readFileSync(new URL("../golden/recipe-dpwm.safetensors", import.meta.url)));
  const [start, codes] = [recipe.encode(obs), recipe.encodeActions(a7)];
  assert.equal(codes.length, 7);
  for (const k of [0, 8, 2.5, -1, NaN]) rejects(() => recipe.predictCoded(start, codes, k), new RegExp(`k: expected a whole number of actions in 1..=7, got ${k}`));
  rejects(() => recipe.encodeActions(new Float32Array(6).fill(NaN)), /not finite/);
  rejects(() => recipe.predictCoded(stateModel.encode(obs), codes, 1), /encoded by another model/);
  rejects(() => stateModel.predictCoded(stateModel.encode(obs), codes, 1), /encoded by another model/);
  rejects(() => recipe.predictCoded(codes, codes, 1), /EncodedObservation/);
  rejects(() => recipe.predictCoded(start, start, 1), /EncodedActions/);
  assert.equal(recipe.predictCoded(start, codes, 7).length, 18);
  codes.free();
  rejects(() => recipe.predictCoded(start, codes, 1), /this object was freed/);
  start.free();
  recipe.free();
});

test("the model still predicts after every error", () => {
  const out = stateModel.predict(obs, a7);
  assert.ok(scaledDiff(state.io["pred.K7"], out) <= 1e-6);
  assert.ok(pixelModel.predict(pixel.io.obs, Uint8Array.from(pixel.io["actions.K7"])).length === 160 * 160 * 4);
});

test("compareObjects: frames of the given size, named when they are not", () => {
  const frame = pixel.io.obs;
  const same = compareObjects(frame, frame, 160, 160);
  for (const k of ["agentDy", "opponentDy"]) assert.ok(same[k] === null || same[k] === 0, `${k} ${same[k]}`);
  rejects(() => compareObjects(new Uint8Array(5), frame, 160, 160), /pred: expected a 160×160 RGB or RGBA frame, got 5 values/);
  rejects(() => compareObjects(frame, frame, 0, 160), /pred: expected a 0×160 RGB or RGBA frame/);
  rejects(() => compareObjects(frame, frame, 2 ** 31, 2 ** 31), /expected a 2147483648×2147483648 RGB or RGBA frame/);
  rejects(() => compareObjects({}, frame, 160, 160), /pred: expected a Uint8Array or Uint8ClampedArray frame, got an object/);
});

test("locateObjects and chaseBall: the ball and the paddles where a frame draws them, null where it does not; the paddle sent after the ball", () => {
  // Pong's court (dpwm::objects' colours) with a 4 × 2 ball at rows 40–43, columns 60–61 and the
  // agent's paddle at rows 100–115 of its columns 140–143; no opponent.
  const frame = new Uint8Array(160 * 160 * 4);
  for (let i = 0; i < 160 * 160; i++) frame.set([144, 72, 17, 255], 4 * i);
  const paint = (rows, cols, rgb) => {
    for (let r = rows[0]; r < rows[1]; r++) for (let c = cols[0]; c < cols[1]; c++) frame.set(rgb, 4 * (160 * r + c));
  };
  paint([40, 44], [60, 62], [236, 236, 236]);
  paint([100, 116], [140, 144], [92, 186, 92]);
  assert.deepEqual(locateObjects(frame, 160, 160), { agent: 107.5, opponent: null, ball: [41.5, 60.5] });
  const rgb = frame.filter((_, i) => i % 4 !== 3);
  assert.deepEqual(locateObjects(rgb, 160, 160), locateObjects(frame, 160, 160));
  rejects(() => locateObjects(new Uint8Array(5), 160, 160), /frame: expected a 160×160 RGB or RGBA frame, got 5 values/);
  rejects(() => locateObjects([1, 2, 3], 1, 1), /frame: expected a Uint8Array or Uint8ClampedArray frame, got an Array/);
  // The ball 66 rows above the paddle's centre: up (ALE's 2); below it, down (3); level, no-op.
  assert.equal(chaseBall(frame, 160, 160), 2);
  paint([40, 44], [60, 62], [144, 72, 17]);
  paint([130, 134], [60, 62], [236, 236, 236]);
  assert.equal(chaseBall(frame, 160, 160), 3);
  paint([130, 134], [60, 62], [144, 72, 17]);
  paint([106, 110], [60, 62], [236, 236, 236]);
  assert.equal(chaseBall(frame, 160, 160), 0);
  rejects(() => chaseBall(new Uint8Array(5), 160, 160), /frame: expected a 160×160 RGB or RGBA frame/);
  // In flight: the ball found at least 6 rows from the top and bottom rows (its centre 107.5 here).
  assert.equal(ballInFlight(frame, 160, 160), true);
  paint([106, 110], [60, 62], [144, 72, 17]);
  assert.equal(ballInFlight(frame, 160, 160), false, "no ball");
  paint([2, 6], [60, 62], [236, 236, 236]);
  assert.equal(ballInFlight(frame, 160, 160), false, "at the top wall (centre 3.5)");
  rejects(() => ballInFlight(new Uint8Array(5), 160, 160), /frame: expected a 160×160 RGB or RGBA frame/);
});

test("setBallSharp: the ball drawn whole or as trained, refused by name for a bad presence or a model without a ball head", async () => {
  const ball = await fixture("ball-dpwm");
  const soft = WorldModel.fromBytes(ball.weights);
  const model = WorldModel.fromBytes(ball.weights);
  const a = ball.io["actions.K7"];
  const before = model.predict(ball.io.obs, a);
  const encoded = model.encode(ball.io.obs);
  model.setBallSharp(0.3);
  assert.equal(model.info.config.ball_sharp, Math.fround(0.3));
  // An encoding is its model's own: one made before the change is refused after it.
  rejects(() => model.predictEncoded(encoded, a), /another model/);
  model.setBallSharp(0);
  assert.deepEqual(model.predict(ball.io.obs, a), soft.predict(ball.io.obs, a));
  for (const bad of [1, -0.5, NaN, "0.3", null]) {
    rejects(() => model.setBallSharp(bad), /setBallSharp: .*(ball_sharp|expected a number)/);
  }
  assert.deepEqual(model.predict(ball.io.obs, a), before, "the model is as it was");
  rejects(() => pixelModel.setBallSharp(0.3), /setBallSharp: .*ball_sharp .*needs ball = true/);
});
