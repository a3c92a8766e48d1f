/* tslint:disable */
/* eslint-disable */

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



/**
 * φ's codes of every prefix of one action sequence (`model.encodeActions`), for
 * `model.predictCoded`.
 */
export class EncodedActions {
    private constructor();
    free(): void;
    [Symbol.dispose](): void;
    /**
     * `T`, the number of actions (the longest prefix) it holds.
     */
    readonly length: number;
}

/**
 * Observations through the model's encoder (`model.encode`), for `model.predictEncoded`.
 */
export class EncodedObservation {
    private constructor();
    free(): void;
    [Symbol.dispose](): void;
    /**
     * The number of observations it holds.
     */
    readonly length: number;
}

/**
 * MPC over one world model for one episode at a time.
 */
export class Planner {
    free(): void;
    [Symbol.dispose](): void;
    /**
     * `decide` with the plans scored on `rollout(state, plans, horizons)`: `plans` an Array of
     * `Float32Array`s of `horizon × actionDim` actions, `horizons` the steps to report; it
     * returns a `Float32Array` of every plan's raw states at those steps, plan by plan.
     */
    decideWith(state: Float32Array, rollout: (state: Float32Array, plans: Float32Array[], horizons: Uint32Array) => Float32Array): Decision;
    /**
     * The next `replan` actions from the raw state `[qpos, qvel]` (a `Float32Array`):
     * `{ actions, plan, predictedReturn, evaluations }`, `actions` and `plan` `Float32Array`s.
     */
    decide(model: WorldModel, state: Float32Array): Decision;
    /**
     * The decision after the tells (`Decision`); the plan shifts for the next one.
     */
    finish(): Decision;
    /**
     * A planner for `task` (cheetah-run, hopper-hop, walker-run) over dynamics a JS function
     * computes (`decideWith`), e.g. the true simulator's rollouts.
     */
    static forTask(task: string, settings: PlanSettings | undefined): Planner;
    /**
     * A planner for `model` (a state model of cheetah-run, hopper-hop or walker-run).
     * `settings` names some of `samples`, `iterations`, `horizon`, `elites`, `noise`,
     * `minNoise`, `temperature`, `replan`, `stride`, `seed`; the others keep their defaults
     * (docs/planning.md). An unknown name or a value out of range throws, naming it.
     */
    constructor(model: WorldModel, settings: PlanSettings | undefined);
    /**
     * The next iteration's candidate plans (ask), `samples` `Float32Array`s of `horizon ×
     * actionDim` actions: predict their states at `horizons` (e.g. over Web Workers, each with
     * its own model: `model.predictHorizons`) and hand them to `tell`; after `iterations` tells,
     * `finish` gives the decision. `decide` is the three in one call.
     */
    propose(): Float32Array[];
    /**
     * A new episode: the plan back to zeros, the random stream back to its seed.
     */
    reset(): void;
    /**
     * The proposed plans' raw states at `horizons`, plan by plan (tell): refits the plan
     * distribution to the best of them.
     */
    tell(states: Float32Array): void;
    /**
     * The steps ahead at which the planner reads a plan's states (`stride`-th, and the end).
     */
    readonly horizons: Uint32Array;
    /**
     * The settings in force, every one named.
     */
    readonly settings: PlanSettings;
}

/**
 * A trained world model. Every method throws an `Error` naming the problem on bad input (wrong
 * type or length, a value out of range, a call over the limits, a freed object: docs/reliability.md),
 * and the model stays usable.
 */
export class WorldModel {
    private constructor();
    free(): void;
    [Symbol.dispose](): void;
    /**
     * φ's codes of every prefix of one action sequence, computed in one pass, for
     * `predictCoded`: many predictions along one sequence (a replay) then cost `g` and `D`
     * alone, whatever their `K`. A DPWM with a causal φ only (the CPU recipe's).
     */
    encodeActions(actions: Actions): EncodedActions;
    /**
     * `E(o)` for one observation or several back to back, computed once for repeated predictions
     * (`predictEncoded`): a replay or a planner that queries the same start again and again.
     */
    encode(obs: Observation): EncodedObservation;
    /**
     * Loads a `.safetensors` weights file written by `dpwm train`, from its bytes (a
     * `Uint8Array`, e.g. a Node `Buffer`, or an `ArrayBuffer`).
     */
    static fromBytes(bytes: Uint8Array | ArrayBuffer): WorldModel;
    /**
     * `B` endpoint predictions in one batched pass (e.g. candidate plans): `obs` is one
     * observation shared by every sequence (encoded once) or `B` of them back to back,
     * `sequences` an array of `B` action sequences (lengths may differ). Returns the `B`
     * predictions back to back.
     */
    predictBatch(obs: Observation, sequences: Array<Actions>): Prediction;
    /**
     * The prediction after the first `k` actions of `codes` from one encoded observation:
     * `predictEncoded(encoded, actions.subarray(0, k · step))`'s values (in exact numerics its
     * bits).
     */
    predictCoded(encoded: EncodedObservation, codes: EncodedActions, k: number): Prediction;
    /**
     * `predict` (one action sequence) or `predictBatch` (an array of them) from `encode`'s
     * result: one encoded observation shared by every sequence, or one per sequence. The same
     * values as `predict` / `predictBatch`, without running `E` again.
     */
    predictEncoded(encoded: EncodedObservation, actions: Actions | Array<Actions>): Prediction;
    /**
     * For one observation and `B` action sequences of one length `T`, the predictions after
     * each of `horizons` steps (`1..=T`), `B × horizons.length` back to back, sequence by
     * sequence: a plan's states as the planner scores them (`planner.propose` / `tell`).
     */
    predictHorizons(obs: Observation, sequences: Array<Actions>, horizons: Uint32Array | number[]): Prediction;
    /**
     * Predictions for every prefix `1..=T` of `actions`, each an independent query from `obs`,
     * back to back (`T` states, or `T` RGBA frames).
     */
    predictPrefixes(obs: Observation, actions: Actions): Prediction;
    /**
     * One endpoint prediction `o_{t+K}` from `obs` and `K` actions. States come back as a
     * `Float32Array`; frames as `H×W×4` RGBA bytes (`Uint8ClampedArray`, for `ImageData`).
     */
    predict(obs: Observation, actions: Actions): Prediction;
    /**
     * Draws a Pong model's predicted ball whole where its head's presence reaches `sharp`, not
     * at all below (0: as trained, the squared error's faint hedge; `model.ball_sharp`):
     * for play, where a visitor wants a ball rather than the error's best guess. Refused by
     * name for a model without a ball head or `sharp` outside `[0, 1)`. An encoding made
     * before is refused after (this model's fingerprint changes with it).
     */
    setBallSharp(sharp: number): void;
    /**
     * Sets `numerics`: `"fast"` or `"exact"`.
     */
    setNumerics(mode: Numerics): void;
    /**
     * The model's metadata as a plain object.
     */
    readonly info: ModelInfo;
    /**
     * How predictions multiply: `"exact"` (the default): the same bits as the native crate gives
     * in exact mode, on every CPU, and as fast as `"fast"` in wasm; or `"fast"`, the kernels a
     * native build picks by speed (docs/numerics.md).
     */
    readonly numerics: Numerics;
}

/**
 * Whether this frame shows the ball in flight, away from the walls (`dpwm::objects::in_flight`):
 * where two such frames give the ball's velocity, the Pong page's play re-anchors early.
 */
export function ballInFlight(frame: Uint8Array | Uint8ClampedArray, height: number, width: number): boolean;

/**
 * The action (ALE Pong's: 0 no-op, 2 up, 3 down) that moves the agent's paddle towards the ball
 * this frame shows, as the datasets' `chase-ball` player does (`dpwm::objects::chase`): a player
 * for the model's imagined frames.
 */
export function chaseBall(frame: Uint8Array | Uint8ClampedArray, height: number, width: number): number;

/**
 * Pong's objects in a predicted frame against the true one (`dpwm::objects`): the paddles' `|Δy|`
 * (px) and row IoU, and the ball's distance (`-1`: not drawn); `null` where the true frame lacks
 * the object. Frames as `height × width` RGB or RGBA bytes.
 */
export function compareObjects(pred: Uint8Array | Uint8ClampedArray, truth: Uint8Array | Uint8ClampedArray, height: number, width: number): ObjectScores;

/**
 * Pong's objects in one frame (`dpwm::objects`, as `compareObjects` finds them): each paddle's
 * centre row and the ball's centre `[row, column]` (px), `null` where the frame shows none — e.g.
 * in a frame the model imagined. A frame as `height × width` RGB or RGBA bytes.
 */
export function locateObjects(frame: Uint8Array | Uint8ClampedArray, height: number, width: number): ObjectPlaces;

/**
 * Whether this module is the relaxed-SIMD build (`dpwm_relaxed_bg.wasm`, which `wasmFile()`
 * picks where the engine has relaxed SIMD): fast numerics then multiply-add in one instruction,
 * fused where the CPU has FMA. Exact numerics never use it.
 */
export function relaxedSimd(): boolean;

/**
 * dm_control's reward of one raw state `[qpos, qvel]` of `task` (cheetah-run, hopper-hop,
 * walker-run): what the planner scores predicted states by.
 */
export function taskReward(task: string, state: Float32Array): number;

export type InitInput = RequestInfo | URL | Response | BufferSource | WebAssembly.Module;

export interface InitOutput {
    readonly memory: WebAssembly.Memory;
    readonly __wbg_encodedactions_free: (a: number, b: number) => void;
    readonly __wbg_encodedobservation_free: (a: number, b: number) => void;
    readonly __wbg_planner_free: (a: number, b: number) => void;
    readonly __wbg_worldmodel_free: (a: number, b: number) => void;
    readonly ballInFlight: (a: unknown, b: number, c: number) => [number, number, number];
    readonly chaseBall: (a: unknown, b: number, c: number) => [number, number, number];
    readonly compareObjects: (a: unknown, b: unknown, c: number, d: number) => [number, number, number];
    readonly encodedactions_length: (a: number) => number;
    readonly encodedobservation_length: (a: number) => number;
    readonly locateObjects: (a: unknown, b: number, c: number) => [number, number, number];
    readonly planner_decide: (a: number, b: number, c: unknown) => [number, number, number];
    readonly planner_decideWith: (a: number, b: unknown, c: unknown) => [number, number, number];
    readonly planner_finish: (a: number) => [number, number, number];
    readonly planner_forTask: (a: number, b: number, c: unknown) => [number, number, number];
    readonly planner_horizons: (a: number) => [number, number];
    readonly planner_new: (a: number, b: unknown) => [number, number, number];
    readonly planner_propose: (a: number) => unknown;
    readonly planner_reset: (a: number) => void;
    readonly planner_settings: (a: number) => [number, number, number];
    readonly planner_tell: (a: number, b: unknown) => [number, number];
    readonly relaxedSimd: () => number;
    readonly taskReward: (a: number, b: number, c: unknown) => [number, number, number];
    readonly worldmodel_encode: (a: number, b: unknown) => [number, number, number];
    readonly worldmodel_encodeActions: (a: number, b: unknown) => [number, number, number];
    readonly worldmodel_fromBytes: (a: unknown) => [number, number, number];
    readonly worldmodel_info: (a: number) => [number, number, number];
    readonly worldmodel_numerics: (a: number) => [number, number];
    readonly worldmodel_predict: (a: number, b: unknown, c: unknown) => [number, number, number];
    readonly worldmodel_predictBatch: (a: number, b: unknown, c: unknown) => [number, number, number];
    readonly worldmodel_predictCoded: (a: number, b: number, c: number, d: number) => [number, number, number];
    readonly worldmodel_predictEncoded: (a: number, b: number, c: unknown) => [number, number, number];
    readonly worldmodel_predictHorizons: (a: number, b: unknown, c: unknown, d: number, e: number) => [number, number, number];
    readonly worldmodel_predictPrefixes: (a: number, b: unknown, c: unknown) => [number, number, number];
    readonly worldmodel_setBallSharp: (a: number, b: unknown) => [number, number];
    readonly worldmodel_setNumerics: (a: number, b: unknown) => [number, number];
    readonly __wbindgen_malloc: (a: number, b: number) => number;
    readonly __wbindgen_realloc: (a: number, b: number, c: number, d: number) => number;
    readonly __wbindgen_free: (a: number, b: number, c: number) => void;
    readonly __wbindgen_exn_store: (a: number) => void;
    readonly __externref_table_alloc: () => number;
    readonly __wbindgen_externrefs: WebAssembly.Table;
    readonly __externref_drop_slice: (a: number, b: number) => void;
    readonly __externref_table_dealloc: (a: number) => void;
    readonly __wbindgen_start: () => void;
}

export type SyncInitInput = BufferSource | WebAssembly.Module;

/**
 * Instantiates the given `module`, which can either be bytes or
 * a precompiled `WebAssembly.Module`.
 *
 * @param {{ module: SyncInitInput }} module - Passing `SyncInitInput` directly is deprecated.
 *
 * @returns {InitOutput}
 */
export function initSync(module: { module: SyncInitInput } | SyncInitInput): InitOutput;

/**
 * If `module_or_path` is {RequestInfo} or {URL}, makes a request and
 * for everything else, calls `WebAssembly.instantiate` directly.
 *
 * @param {{ module_or_path: InitInput | Promise<InitInput> }} module_or_path - Passing `InitInput` directly is deprecated.
 *
 * @returns {Promise<InitOutput>}
 */
export default function __wbg_init (module_or_path?: { module_or_path: InitInput | Promise<InitInput> } | InitInput | Promise<InitInput>): Promise<InitOutput>;

/**
 * The module for this engine: `dpwm_relaxed_bg.wasm` where it validates wasm's relaxed SIMD
 * (fast numerics then multiply-add in one instruction), `dpwm_bg.wasm` elsewhere. `init()`
 * fetches it; hand its bytes to `init` where there is no fetch (Node).
 */
export function wasmFile(): "dpwm_bg.wasm" | "dpwm_relaxed_bg.wasm";
