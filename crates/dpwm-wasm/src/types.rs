//! The TypeScript types of what the API takes and gives (`dpwm.d.ts`): the shapes the `dpwm`
//! crate's serde derives produce (`model.info`, `compareObjects`) and the planner's objects.
//! tests/node/types.test.mjs holds them to the objects the package really returns.

use wasm_bindgen::prelude::*;

#[wasm_bindgen(typescript_custom_section)]
const TYPES: &str = r#"
/** How predictions multiply (`model.numerics`): docs/numerics.md. */
export type Numerics = "fast" | "exact";

/** What a model observes: a physics state `[qpos, qvel]`, or RGB frames. */
export type ObsSpace =
  | { type: "state"; dim: number }
  | { type: "pixels"; channels: number; height: number; width: number };

/** What a model is driven by: `dim` reals per step, or one of `n` discrete actions. */
export type ActionSpace = { type: "continuous"; dim: number } | { type: "discrete"; n: number };

/**
 * An observation (several back to back where a call takes several): a state's floats, or a
 * frame's RGB or RGBA bytes (`Uint8ClampedArray`: RGBA, as `ImageData` gives), or its floats in
 * `[0, 1]`.
 */
export type Observation = Float32Array | Uint8Array | Uint8ClampedArray;

/** One action sequence: `K × dim` floats (continuous), or `K` action indices (discrete). */
export type Actions = Float32Array | Uint8Array;

/** Predictions back to back: states as floats, frames as `H × W × 4` RGBA bytes. */
export type Prediction = Float32Array | Uint8ClampedArray;

/** `E` for states (DPWM). */
export interface StateEncoderConfig { width: number; layers: number }
/** `E` / `D` for frames (DPWM). */
export interface PixelCodecConfig { channels: number[]; groups: number }
/** `φ`, the action sequence encoder (DPWM); the optional fields are options beyond the paper. */
export interface ActionEncoderConfig {
  d_model: number;
  layers: number;
  heads: number;
  ffn_mult: number;
  dropout: number;
  window: number;
  rope_theta: number;
  horizon_code?: number;
  last_token?: boolean;
  causal?: boolean;
}
/** `g`, the FiLM dynamics (DPWM). */
export interface DynamicsConfig { hidden: number; blocks: number }
/** A DPWM (docs/model.md); the optional fields are options beyond the paper. */
export interface DpwmConfig {
  kind: "dpwm";
  obs: ObsSpace;
  actions: ActionSpace;
  latent: number;
  state_encoder: StateEncoderConfig;
  pixel_codec: PixelCodecConfig;
  action_encoder: ActionEncoderConfig;
  dynamics: DynamicsConfig;
  residual?: boolean;
  residual_gate?: boolean;
  frames?: number;
  skip?: number;
  ball?: boolean;
  ball_track?: boolean;
  ball_bounce?: boolean;
  ball_serve?: boolean;
  ball_sharp?: number;
}
/** The one-step MLP baseline. */
export interface OneStepConfig {
  kind: "one_step";
  obs: ObsSpace;
  actions: ActionSpace;
  width: number;
  layers: number;
}
/** ADM, the GRU baseline with backtracking (`m`: its backtracking length). */
export interface AdmConfig {
  kind: "adm";
  obs: ObsSpace;
  actions: ActionSpace;
  hidden: number;
  gru_layers: number;
  res_blocks: number;
  dropout: number;
  m: number;
}
/** One of MoSim's residual MLPs. */
export interface ResMlpConfig { blocks: number; width: number }
/** MoSim, the neural ODE baseline. */
export interface MoSimConfig {
  kind: "mosim";
  obs: ObsSpace;
  actions: ActionSpace;
  nq: number;
  nv: number;
  dt: number;
  substeps: number;
  free_joint: boolean;
  m_net: ResMlpConfig;
  b_net: ResMlpConfig;
  a_net: ResMlpConfig;
  c_net: ResMlpConfig;
  state_mean: number[];
  state_std: number[];
}
/** A model's architecture, by `kind`. */
export type ModelConfig = DpwmConfig | OneStepConfig | AdmConfig | MoSimConfig;

/** How the weights were made (`dataset_hash`: empty for an untrained model). */
export interface Provenance { dataset_hash: string; k_max: number; steps: number; seed: number }

/** `model.info`. `frames` > 1: every observation is `frames` frames back to back, oldest first. */
export interface ModelInfo {
  kind: ModelConfig["kind"];
  env: string;
  obsSpace: ObsSpace;
  actionSpace: ActionSpace;
  frames: number;
  kMax: number;
  maxHorizon: number;
  parameters: number;
  config: ModelConfig;
  provenance: Provenance;
}

/**
 * `compareObjects`' result: the paddles' `|Δy|` (px) and row IoU, the ball's distance (px; `-1`
 * where the prediction draws none); `null` where the true frame lacks the object.
 */
export interface ObjectScores {
  agentDy: number | null;
  agentIou: number | null;
  opponentDy: number | null;
  opponentIou: number | null;
  ball: number | null;
}

/**
 * `locateObjects`' result: each paddle's centre row and the ball's centre `[row, column]` (px);
 * `null` where the frame shows none.
 */
export interface ObjectPlaces {
  agent: number | null;
  opponent: number | null;
  ball: [number, number] | null;
}

/** The planner's settings (docs/planning.md): those given in `new Planner`, all from `settings`. */
export interface PlanSettings {
  samples?: number;
  iterations?: number;
  horizon?: number;
  elites?: number;
  noise?: number;
  minNoise?: number;
  min_noise?: number;
  temperature?: number;
  replan?: number;
  stride?: number;
  seed?: number;
}

/** What `planner.decide` chose: the `replan` actions to execute and the whole plan. */
export interface Decision {
  actions: Float32Array;
  plan: Float32Array;
  predictedReturn: number;
  evaluations: number;
}
"#;
