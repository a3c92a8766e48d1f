// The native golden outputs, recomputed by the npm package in Node.
import { test } from "node:test";
import assert from "node:assert/strict";
import { WorldModel, relaxedSimd, wasmFile } from "./setup.mjs";
import { HORIZONS, NAMES, actionsFor, checkFixture, fixture, scaledDiff, tolerance } from "./fixtures.mjs";
import { exactOutputs, firstBitDifference } from "./exact.mjs";

// The relaxed-SIMD module's fast mode rounds a multiply-add once where native's gemm and the
// simd128 module round in their own orders: twice the tolerance (make test runs this file with
// each module). Exact mode keeps its bits in both.
const fastTolerance = relaxedSimd() ? (name, steps) => 2 * tolerance(name, steps) : tolerance;

test("the module running is the one wasmFile() names for this engine", () => {
  assert.equal(relaxedSimd(), wasmFile() === "dpwm_relaxed_bg.wasm");
});

for (const name of NAMES) {
  test(`golden ${name}: Node matches native`, async (t) => {
    const { worst, flips } = checkFixture(WorldModel, name, await fixture(name), fastTolerance);
    t.diagnostic(`${name}: max scaled |Δ| ${worst.toExponential(2)}, frame bytes flipped at a rounding edge ${flips}`);
  });
}

for (const name of NAMES) {
  test(`golden ${name}: in exact mode Node gives native's bits`, async () => {
    const { weights, io, exact } = await fixture(name);
    assert.ok(exact, `${name}.exact.safetensors is missing`);
    assert.equal(firstBitDifference(exact, exactOutputs(WorldModel, weights, io)), null);
  });
}

test("a two-frame model says so and takes its two frames back to back, oldest first", async () => {
  const { weights, io } = await fixture("two-frame-dpwm");
  const model = WorldModel.fromBytes(weights);
  assert.equal(model.info.frames, 2);
  const frame = 160 * 160 * 3;
  assert.equal(io.obs.length, 2 * frame);
  const a = actionsFor(model, io["actions.K7"]);
  // The earlier frame matters, and one frame alone is refused, naming what it takes.
  const swapped = new Uint8Array([...io.obs.subarray(frame), ...io.obs.subarray(0, frame)]);
  assert.notDeepEqual(model.predict(swapped, a), model.predict(io.obs, a));
  assert.throws(() => model.predict(io.obs.subarray(0, frame), a), /observations: expected 153600 values, got 76800/);
  const one = WorldModel.fromBytes((await fixture("pixel-dpwm")).weights);
  assert.equal(one.info.frames, 1);
  model.free();
  one.free();
});

test("numerics: exact by default, fast on request, anything else a clear error", async () => {
  const { weights } = await fixture("state-dpwm");
  const model = WorldModel.fromBytes(weights);
  assert.equal(model.numerics, "exact");
  model.setNumerics("fast");
  assert.equal(model.numerics, "fast");
  model.setNumerics("exact");
  for (const bad of ["EXACT", 1, undefined, { mode: "exact" }]) {
    assert.throws(() => model.setNumerics(bad), /setNumerics: numerics: expected "fast" or "exact", got/);
  }
  assert.equal(model.numerics, "exact");
  model.setNumerics("fast");
  assert.equal(model.numerics, "fast");
  model.free();
});

test("predictBatch equals one predict per sequence", async () => {
  const { weights, io } = await fixture("state-dpwm");
  const model = WorldModel.fromBytes(weights);
  const seqs = HORIZONS.map((k) => io[`actions.K${k}`]);
  const batch = model.predictBatch(io.obs, seqs);
  const dim = model.info.obsSpace.dim;
  assert.equal(batch.length, seqs.length * dim);
  seqs.forEach((a, b) => {
    const one = model.predict(io.obs, a);
    assert.ok(scaledDiff(one, batch.subarray(b * dim, (b + 1) * dim)) <= 1e-6);
  });
});

test("predictCoded gives predictEncoded's bits on every prefix, for causal DPWMs of states and frames", async () => {
  for (const name of ["recipe-dpwm", "recipe-pixel-dpwm", "track-dpwm"]) {
    const { weights, io } = await fixture(name);
    const model = WorldModel.fromBytes(weights);
    assert.ok(model.info.config.action_encoder.causal, name);
    const actions = actionsFor(model, io["actions.prefix"]);
    const step = model.info.actionSpace.type === "continuous" ? model.info.actionSpace.dim : 1;
    const [start, codes] = [model.encode(io.obs), model.encodeActions(actions)];
    assert.equal(codes.length, actions.length / step);
    for (let k = 1; k <= codes.length; k++) {
      assert.deepEqual(model.predictCoded(start, codes, k), model.predictEncoded(start, actions.subarray(0, k * step)), `${name} K = ${k}`);
    }
    codes.free();
    start.free();
    model.free();
  }
});

test("predictEncoded equals predict and predictBatch, for states and frames", async () => {
  for (const name of ["state-dpwm", "pixel-dpwm", "two-frame-dpwm"]) {
    const { weights, io } = await fixture(name);
    const model = WorldModel.fromBytes(weights);
    const seqs = HORIZONS.map((k) => actionsFor(model, io[`actions.K${k}`]));
    const start = model.encode(io.obs);
    assert.equal(start.length, 1);
    for (const a of seqs) assert.deepEqual(model.predictEncoded(start, a), model.predict(io.obs, a), name);
    assert.deepEqual(model.predictEncoded(start, seqs), model.predictBatch(io.obs, seqs), name);
    start.free();
    model.free();
  }
});
