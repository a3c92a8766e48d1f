// The native golden outputs, recomputed by the npm package in Node.
import { test } from "node:test";
import assert from "node:assert/strict";
import { WorldModel } from "./setup.mjs";
import { HORIZONS, NAMES, fixture, frameFlips, scaledDiff, tolerance } from "./fixtures.mjs";

/** The fixture's action array as the JS API takes it for this model. */
function actionsFor(model, values) {
  return model.info.actionSpace.type === "discrete" ? Uint8Array.from(values) : values;
}

for (const name of NAMES) {
  test(`golden ${name}: Node matches native`, async (t) => {
    const { weights, io } = await fixture(name);
    const model = WorldModel.fromBytes(weights);
    const space = model.info.obsSpace;
    const plane = space.type === "pixels" ? space.height * space.width : 0;
    // Agreement rules of tests/fixtures.rs: floats within `tolerance`, frames equal up to
    // rounding-edge flips.
    const compare = (key, out, steps) => {
      if (plane) return { flips: frameFlips(io[`pred.${key}`], io[`rgba.${key}`], out, plane), diff: 0 };
      const diff = scaledDiff(io[`pred.${key}`], out);
      assert.ok(diff <= tolerance(name, steps), `${name} ${key}: Node differs from native by ${diff}`);
      return { flips: 0, diff };
    };
    let worst = 0, flips = 0;
    for (const k of HORIZONS) {
      const out = model.predict(io.obs, actionsFor(model, io[`actions.K${k}`]));
      assert.ok(plane ? out instanceof Uint8ClampedArray : out instanceof Float32Array);
      const r = compare(`K${k}`, out, k);
      worst = Math.max(worst, r.diff);
      flips += r.flips;
    }
    const prefix = actionsFor(model, io["actions.prefix"]);
    const steps = io["actions.prefix"].length / io["actions.K1"].length;
    const r = compare("prefix", model.predictPrefixes(io.obs, prefix), steps);
    worst = Math.max(worst, r.diff);
    flips += r.flips;
    t.diagnostic(`${name}: max scaled |Δ| ${worst.toExponential(2)}, frame bytes flipped at a rounding edge ${flips}`);
    model.free();
  });
}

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

test("predictEncoded equals predict and predictBatch, for states and frames", async () => {
  for (const name of ["state-dpwm", "pixel-dpwm"]) {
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
