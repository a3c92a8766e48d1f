// dpwm.d.ts against what the package really returns: every object's keys are the fields its
// interface declares (the optional ones may be absent), on a model of every kind, and the file
// declares no `any`.
import { test } from "node:test";
import assert from "node:assert/strict";
import { readFile } from "node:fs/promises";
import { Planner, WorldModel, compareObjects, locateObjects } from "./setup.mjs";

const dts = await readFile(new URL("../../pkg/dpwm.d.ts", import.meta.url), "utf8");
const root = new URL("../../", import.meta.url);

/** `interface name`'s fields: { required: [...], optional: [...] }. */
function fields(name) {
  const body = dts.match(new RegExp(`export interface ${name} \\{([^}]*)\\}`))?.[1];
  assert.ok(body, `dpwm.d.ts declares interface ${name}`);
  const all = [...body.replace(/\/\*\*[\s\S]*?\*\//g, "").matchAll(/(\w+)(\??):/g)];
  return { required: all.filter((m) => !m[2]).map((m) => m[1]), optional: all.filter((m) => m[2]).map((m) => m[1]) };
}

/** `value`'s keys are `name`'s fields: all the required ones, optional ones only if declared. */
function conforms(value, name) {
  const { required, optional } = fields(name);
  const keys = Object.keys(value);
  for (const k of required) assert.ok(keys.includes(k), `${name}.${k} is declared and missing`);
  for (const k of keys) assert.ok(required.includes(k) || optional.includes(k), `${name} lacks '${k}'`);
}

const CONFIG = { dpwm: "DpwmConfig", one_step: "OneStepConfig", adm: "AdmConfig", mosim: "MoSimConfig" };
const models = [
  "tests/golden/state-dpwm.safetensors", "tests/golden/pixel-dpwm.safetensors",
  "tests/golden/one-step.safetensors", "tests/golden/adm.safetensors", "tests/golden/mosim.safetensors",
  "tests/golden/track-dpwm.safetensors",
  "www/assets/pong.safetensors", "docs/results/weights/cheetah-run/planning/dpwm.safetensors",
];

test("no `any` in dpwm.d.ts", () => {
  assert.deepEqual(dts.match(/\bany\b/g), null);
});

for (const path of models) {
  test(`model.info of ${path} is a ModelInfo`, async () => {
    const model = WorldModel.fromBytes(await readFile(new URL(path, root)));
    const info = model.info;
    conforms(info, "ModelInfo");
    conforms(info.provenance, "Provenance");
    conforms(info.config, CONFIG[info.kind]);
    assert.equal(info.config.kind, info.kind);
    if (info.kind === "dpwm") {
      for (const [key, name] of [["state_encoder", "StateEncoderConfig"], ["pixel_codec", "PixelCodecConfig"],
        ["action_encoder", "ActionEncoderConfig"], ["dynamics", "DynamicsConfig"]]) conforms(info.config[key], name);
    }
    if (info.kind === "mosim") for (const k of ["m_net", "b_net", "a_net", "c_net"]) conforms(info.config[k], "ResMlpConfig");
    assert.ok(["fast", "exact"].includes(model.numerics));
    const pred = info.obsSpace.type === "state"
      ? model.predict(new Float32Array(info.obsSpace.dim), new Float32Array(info.actionSpace.dim))
      : model.predict(new Uint8Array(info.frames * 160 * 160 * 3), new Uint8Array([1]));
    assert.ok(pred instanceof (info.obsSpace.type === "state" ? Float32Array : Uint8ClampedArray));
    model.free();
  });
}

test("compareObjects gives ObjectScores, locateObjects ObjectPlaces, the planner Decisions and PlanSettings", async () => {
  conforms(compareObjects(new Uint8Array(160 * 160 * 3), new Uint8Array(160 * 160 * 3), 160, 160), "ObjectScores");
  conforms(locateObjects(new Uint8Array(160 * 160 * 3), 160, 160), "ObjectPlaces");
  const model = WorldModel.fromBytes(await readFile(new URL("tests/golden/one-step.safetensors", root)));
  const planner = new Planner(model, { samples: 8, horizon: 4, elites: 2 });
  conforms(planner.decide(model, new Float32Array(18)), "Decision");
  const settings = planner.settings;
  const { optional } = fields("PlanSettings");
  for (const k of Object.keys(settings)) assert.ok(optional.includes(k), `PlanSettings lacks '${k}'`);
});
