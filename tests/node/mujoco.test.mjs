// MuJoCo's WebAssembly build (@mujoco/mujoco, pinned) against dm_control: the page's physics
// module (www/planning/physics.js) replays tests/golden/cheetah-physics.json (one cheetah-run
// episode of dm_control from a float32 start, 1000 seeded uniform actions;
// scripts/cheetah-physics.py) and must stay on its trajectory; the package's taskReward on those
// states must give dm_control's return.
import { test } from "node:test";
import assert from "node:assert/strict";
import { readFileSync } from "node:fs";
import loadMujoco from "@mujoco/mujoco";
import { Cheetah, CHEETAH_FILES } from "../../www/planning/physics.js";
import { taskReward } from "./setup.mjs";

const fixture = JSON.parse(readFileSync(new URL("../golden/cheetah-physics.json", import.meta.url), "utf8"));
const files = Object.fromEntries(CHEETAH_FILES.map((f) => [f, readFileSync(new URL(`../../www/assets/cheetah/${f}`, import.meta.url), "utf8")]));
const mujoco = await loadMujoco();

test("MuJoCo in wasm follows dm_control's cheetah for 1000 steps", () => {
  const cheetah = new Cheetah(mujoco, files);
  assert.deepEqual([cheetah.nq, cheetah.nv, cheetah.nu], [fixture.nq, fixture.nv, 6]);
  assert.equal(cheetah.model.opt.timestep, fixture.timestep);
  cheetah.setState(Float64Array.from(fixture.start));
  const errors = {};
  let ret = 0;
  fixture.actions.forEach((a, i) => {
    cheetah.step(a);
    const s = cheetah.state();
    ret += taskReward("cheetah-run", Float32Array.from(s));
    const want = fixture.states[i + 1];
    if (want) errors[i + 1] = Math.max(...want.map((v, j) => Math.abs(v - s[j])));
  });
  console.log("max |Δ state| against dm_control by step:", JSON.stringify(errors));
  for (const [t, e] of Object.entries(errors)) assert.ok(e <= 1e-9, `step ${t}: max |Δ state| ${e}`);
  assert.ok(Math.abs(ret - fixture.return) < 1e-4, `return ${ret} against dm_control's ${fixture.return}`);
  assert.ok(Math.abs(cheetah.state()[0] - fixture.start[0]) > 0.1, "the cheetah moved");
  cheetah.free();
});

test("a state of the wrong size and a missing model file are refused by name", () => {
  const cheetah = new Cheetah(mujoco, files);
  assert.throws(() => cheetah.setState(new Float64Array(17)), /cheetah: a state has 18 values, got 17/);
  cheetah.free();
  const { "common/visual.xml": _, ...partial } = files;
  assert.throws(() => new Cheetah(mujoco, partial), /cheetah: the model file common\/visual.xml is missing/);
});
