// The planning page's own control loop (www/planning/loop.js) in Node: 300 steps of cheetah-run
// in MuJoCo's wasm build with every action chosen by MPC over the planning DPWM, against random
// actions on the same start.
import { test } from "node:test";
import assert from "node:assert/strict";
import { readFileSync } from "node:fs";
import loadMujoco from "@mujoco/mujoco";
import * as dpwm from "./setup.mjs";
import { Cheetah, CHEETAH_FILES } from "../../www/planning/physics.js";
import { Episode } from "../../www/planning/loop.js";

const root = new URL("../../", import.meta.url);
const files = Object.fromEntries(CHEETAH_FILES.map((f) => [f, readFileSync(new URL(`www/assets/cheetah/${f}`, root), "utf8")]));
const mujoco = await loadMujoco();
const weights = readFileSync(new URL("docs/results/weights/cheetah-run/planning/dpwm-long.safetensors", root)); // the page's DPWM (Makefile, www/assets/planning)

function run(mode, steps) {
  const cheetah = new Cheetah(mujoco, files);
  const model = mode === "dpwm" ? dpwm.WorldModel.fromBytes(weights) : null;
  const episode = new Episode({ cheetah, dpwm, model, mode, seed: 3 });
  const x0 = cheetah.state()[0];
  for (let t = 0; t < steps; t++) episode.step();
  const result = { ret: episode.ret, dx: cheetah.state()[0] - x0, rate: episode.decisionsPerSecond, ghosts: episode.predicted([5, 15]) };
  episode.free();
  model?.free();
  cheetah.free();
  return result;
}

test("MPC over DPWM in the page's loop runs the cheetah forward, far beyond random actions", () => {
  const random = run("random", 300);
  const planned = run("dpwm", 300);
  console.log(`300 steps: DPWM return ${planned.ret.toFixed(1)} (Δx ${planned.dx.toFixed(2)} m, ${planned.rate.toFixed(1)} decisions/s); random ${random.ret.toFixed(1)} (Δx ${random.dx.toFixed(2)} m)`);
  assert.ok(planned.ret > 10 * Math.max(random.ret, 1), `DPWM ${planned.ret} against random ${random.ret}`);
  assert.ok(planned.dx > 2, `the cheetah ran ${planned.dx} m`);
  assert.equal(planned.ghosts.length, 2);
  assert.equal(planned.ghosts[1].length, 18);
});

test("MPPI over the true physics (the same planner, MuJoCo rollouts) runs the cheetah too", () => {
  const random = run("random", 100);
  const planned = run("physics", 100);
  console.log(`100 steps: MPPI over MuJoCo return ${planned.ret.toFixed(1)} (Δx ${planned.dx.toFixed(2)} m, ${planned.rate.toFixed(1)} decisions/s); random ${random.ret.toFixed(1)}`);
  assert.ok(planned.ret > 10 * Math.max(random.ret, 1), `MPPI ${planned.ret} against random ${random.ret}`);
  assert.equal(planned.ghosts[1].length, 18);
});

test("a rollout that throws or returns the wrong thing ends the decision with a named error", () => {
  const planner = dpwm.Planner.forTask("cheetah-run", { samples: 8, horizon: 3, elites: 2 });
  const state = new Float32Array(18);
  assert.throws(() => planner.decideWith(state, () => { throw new Error("no physics"); }), /rollout threw 'no physics'/);
  assert.throws(() => planner.decideWith(state, () => new Float32Array(5)), /rollout's result: expected a Float32Array of \d+ values, got/);
  assert.throws(() => planner.decideWith(state, (s, plans, h) => new Float32Array(plans.length * h.length * 18).fill(NaN)), /the prediction is not finite/);
  assert.throws(() => dpwm.Planner.forTask("pong", {}), /no reward for task 'pong'/);
  const d = planner.decideWith(state, (s, plans, h) => new Float32Array(plans.length * h.length * 18));
  assert.equal(d.actions.length, 6);
  planner.free();
});

test("an unknown mode is refused by name", () => {
  const cheetah = new Cheetah(mujoco, files);
  assert.throws(() => new Episode({ cheetah, dpwm, model: null, mode: "greedy" }), /planning: unknown mode 'greedy' \(dpwm, one-step, adm-k3, physics, random\)/);
  cheetah.free();
});
