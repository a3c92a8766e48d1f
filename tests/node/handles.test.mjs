// Forged and aliased handles (scripts/pkg-handles.mjs): an object dpwm did not make, one of
// another class, an alias of a real one, a double free. Each gives an Error naming it, never a
// trap, and every model in the instance predicts its golden values afterwards.
import { test } from "node:test";
import assert from "node:assert/strict";
import { readFile } from "node:fs/promises";
import { Planner, WorldModel } from "./setup.mjs";
import { fixture, scaledDiff } from "./fixtures.mjs";

const state = await fixture("state-dpwm");
const oneStep = await fixture("one-step");
const models = [WorldModel.fromBytes(state.weights), WorldModel.fromBytes(oneStep.weights)];
const obs = state.io.obs;
const a7 = state.io["actions.K7"];
const golden = () => [
  assert.ok(scaledDiff(state.io["pred.K7"], models[0].predict(obs, a7)) <= 1e-6),
  assert.ok(scaledDiff(oneStep.io["pred.K7"], models[1].predict(oneStep.io.obs, oneStep.io["actions.K7"])) <= 1e-6),
];
const forged = /expected a WorldModel made by dpwm, got an object dpwm did not make/;

test("the pointer is not on the object", () => {
  assert.equal(models[0].__wbg_ptr, undefined);
  assert.deepEqual(Object.keys(models[0]), []);
});

test("a WorldModel dpwm did not make: a named error, whatever pointer it claims", () => {
  for (const ptr of [8, 2 ** 32 - 16, -1, 1.5, 0]) {
    const fake = Object.create(WorldModel.prototype);
    fake.__wbg_ptr = ptr;
    assert.throws(() => fake.predict(obs, a7), forged);
    assert.throws(() => fake.info, forged);
    assert.throws(() => fake.encode(obs), forged);
    assert.throws(() => new Planner(fake, {}), forged);
    assert.throws(() => fake.free(), /free: expected a WorldModel made by dpwm/);
  }
  assert.throws(() => WorldModel.prototype.predict.call(5, obs, a7), /expected a WorldModel made by dpwm, got the number 5/);
  golden();
});

test("a method of one class on an object of another: a named error", () => {
  const encoded = models[0].encode(obs);
  const planner = new Planner(models[1], { samples: 8, horizon: 3, elites: 2 });
  const info = Object.getOwnPropertyDescriptor(WorldModel.prototype, "info").get;
  const length = Object.getOwnPropertyDescriptor(Object.getPrototypeOf(encoded), "length").get;
  assert.throws(() => info.call(encoded), /expected a WorldModel made by dpwm, got an EncodedObservation/);
  assert.throws(() => length.call(models[0]), /expected an EncodedObservation made by dpwm, got a WorldModel/);
  assert.throws(() => models[0].predictEncoded(models[1], a7), /expected an EncodedObservation made by dpwm, got a WorldModel/);
  assert.throws(() => planner.decide(encoded, new Float32Array(18)), /expected a WorldModel made by dpwm, got an EncodedObservation/);
  assert.throws(() => WorldModel.prototype.free.call(encoded), /free: expected a WorldModel made by dpwm, got an EncodedObservation/);
  assert.throws(() => WorldModel.prototype.free.call(planner), /free: expected a WorldModel made by dpwm, got a Planner/);
  // A replaced prototype method cannot hand free() another pointer.
  Object.getPrototypeOf(encoded).__destroy_into_raw = () => 8;
  assert.equal(encoded.length, 1);
  assert.equal(planner.decide(models[1], new Float32Array(18)).actions.length, 6);
  planner.free();
  encoded.free();
  golden();
});

test("an alias of a real model, freed, then the model used; a double free is a no-op", async () => {
  const model = WorldModel.fromBytes(await readFile(new URL("../golden/adm.safetensors", import.meta.url)));
  const alias = Object.create(WorldModel.prototype);
  alias.__wbg_ptr = model.__wbg_ptr;
  Object.assign(alias, model);
  assert.throws(() => alias.free(), /free: expected a WorldModel made by dpwm/);
  assert.equal(model.predict(obs, a7).length, 18);
  model.free();
  model.free();
  model[Symbol.dispose]?.();
  assert.throws(() => model.predict(obs, a7), /this object was freed/);
  assert.throws(() => alias.predict(obs, a7), forged);
  golden();
});
