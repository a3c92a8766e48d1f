// The planner through the npm package, as a user calls it: the golden decisions of
// tests/golden/plan.json (native, exact numerics) bit for bit, the reward, and the errors.
import { test } from "node:test";
import assert from "node:assert/strict";
import { readFile } from "node:fs/promises";
import { Planner, WorldModel, taskReward } from "./setup.mjs";

const golden = new URL("../golden/", import.meta.url);

test("the planner chooses the native actions bit for bit", async () => {
  const plan = JSON.parse(await readFile(new URL("plan.json", golden), "utf8"));
  const model = WorldModel.fromBytes(await readFile(new URL(`${plan.model}.safetensors`, golden)));
  const planner = new Planner(model, plan.settings);
  const state = new Float32Array(plan.state);
  for (const want of plan.decisions) {
    const d = planner.decide(model, state);
    assert.deepEqual(Array.from(new Uint32Array(d.actions.buffer.slice(0))), want);
    assert.equal(d.plan.length, plan.settings.horizon * 6);
    assert.equal(d.evaluations, plan.settings.samples * plan.settings.iterations);
  }
  assert.equal(planner.settings.samples, plan.settings.samples);
});

test("settings and inputs are refused by name", async () => {
  const model = WorldModel.fromBytes(await readFile(new URL("state-dpwm.safetensors", golden)));
  assert.throws(() => new Planner(model, { samples: 1 }), /planner: samples = 1 is outside/);
  assert.throws(() => new Planner(model, { sampels: 8 }), /planner settings: .*sampels/);
  assert.throws(() => new Planner(model, { samples: NaN, horizon: 8 }), /planner settings: samples: invalid type: null, expected usize$/);
  assert.throws(() => new Planner(model, { minNoise: 3 }), /min_noise = 3 is outside/);
  const planner = new Planner(model, { samples: 8, horizon: 4, elites: 2 });
  assert.throws(() => planner.decide(model, new Float32Array(5)), /observations: expected 18/);
  assert.throws(() => planner.decide(model, [1, 2]), /state: expected a Float32Array/);
  assert.throws(() => taskReward("humanoid-walk", new Float32Array(10)), /no reward for task 'humanoid-walk'/);
  const still = new Float32Array(18);
  still[9] = 5; // the body's forward speed 5 m/s: half of cheetah-run's top reward
  assert.ok(Math.abs(taskReward("cheetah-run", still) - 0.5) < 1e-6);
});
