/* tslint:disable */
/* eslint-disable */

/** The planner's settings (docs/planning.md): any of them in `new Planner`, all from `settings`. */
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
 * Observations through the model's encoder (`model.encode`), for `model.predictEncoded`.
 */
export class EncodedObservation {
    private constructor();
    free(): void;
    [Symbol.dispose](): void;
    /**
     * How many observations it holds.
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
     * The next `replan` actions from the raw state `[qpos, qvel]` (a `Float32Array`):
     * `{ actions, plan, predictedReturn, evaluations }`, `actions` and `plan` `Float32Array`s.
     */
    decide(model: WorldModel, state: Float32Array): Decision;
    /**
     * A planner for `model` (a state model of cheetah-run, hopper-hop or walker-run).
     * `settings` names any of `samples`, `iterations`, `horizon`, `elites`, `noise`,
     * `minNoise`, `temperature`, `replan`, `stride`, `seed`; the others keep their defaults
     * (docs/planning.md). An unknown name or a value out of range throws, naming it.
     */
    constructor(model: WorldModel, settings: PlanSettings | undefined);
    /**
     * A new episode: the plan back to zeros, the random stream back to its seed.
     */
    reset(): void;
    /**
     * The settings in force, every one named.
     */
    readonly settings: PlanSettings;
}

/**
 * A trained world model.
 */
export class WorldModel {
    private constructor();
    free(): void;
    [Symbol.dispose](): void;
    /**
     * `E(o)` for one observation or several back to back, computed once for many predictions
     * (`predictEncoded`): a replay or a planner that queries the same start again and again.
     */
    encode(obs: any): EncodedObservation;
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
    predictBatch(obs: any, sequences: Array<Float32Array | Uint8Array>): any;
    /**
     * `predict` (one action sequence) or `predictBatch` (an array of them) from `encode`'s
     * result: one encoded observation shared by every sequence, or one per sequence. The same
     * values as `predict` / `predictBatch`, without running `E` again.
     */
    predictEncoded(encoded: EncodedObservation, actions: any): any;
    /**
     * Predictions for every prefix `1..=T` of `actions`, each an independent query from `obs`,
     * back to back (`T` states, or `T` RGBA frames).
     */
    predictPrefixes(obs: any, actions: any): any;
    /**
     * One endpoint prediction `o_{t+K}` from `obs` and `K` actions. States come back as a
     * `Float32Array`; frames as `H×W×4` RGBA bytes (`Uint8ClampedArray`, for `ImageData`).
     */
    predict(obs: any, actions: any): any;
    /**
     * Sets `numerics`: `"fast"` or `"exact"`.
     */
    setNumerics(mode: any): void;
    /**
     * The model's metadata as a plain object.
     */
    readonly info: any;
    /**
     * How predictions multiply: `"exact"` (the default): the same bits as the native crate gives
     * in exact mode, on any CPU, and as fast as `"fast"` in wasm; or `"fast"`, the kernels a
     * native build picks by speed (docs/numerics.md).
     */
    readonly numerics: string;
}

/**
 * Pong's objects in a predicted frame against the true one (`dpwm::objects`): the paddles' `|Δy|`
 * (px) and row IoU, and the ball's distance (`-1`: not drawn); `null` where the true frame lacks
 * the object. Frames as `height × width` RGB or RGBA bytes.
 */
export function compareObjects(pred: any, truth: any, height: number, width: number): any;

/**
 * dm_control's reward of one raw state `[qpos, qvel]` of `task` (cheetah-run, hopper-hop,
 * walker-run): what the planner scores predicted states by.
 */
export function taskReward(task: string, state: Float32Array): number;

export type InitInput = RequestInfo | URL | Response | BufferSource | WebAssembly.Module;

export interface InitOutput {
    readonly memory: WebAssembly.Memory;
    readonly __wbg_encodedobservation_free: (a: number, b: number) => void;
    readonly __wbg_planner_free: (a: number, b: number) => void;
    readonly __wbg_worldmodel_free: (a: number, b: number) => void;
    readonly compareObjects: (a: any, b: any, c: number, d: number) => [number, number, number];
    readonly encodedobservation_length: (a: number) => number;
    readonly planner_decide: (a: number, b: number, c: any) => [number, number, number];
    readonly planner_new: (a: number, b: any) => [number, number, number];
    readonly planner_reset: (a: number) => void;
    readonly planner_settings: (a: number) => [number, number, number];
    readonly taskReward: (a: number, b: number, c: any) => [number, number, number];
    readonly worldmodel_encode: (a: number, b: any) => [number, number, number];
    readonly worldmodel_fromBytes: (a: any) => [number, number, number];
    readonly worldmodel_info: (a: number) => [number, number, number];
    readonly worldmodel_numerics: (a: number) => [number, number];
    readonly worldmodel_predict: (a: number, b: any, c: any) => [number, number, number];
    readonly worldmodel_predictBatch: (a: number, b: any, c: any) => [number, number, number];
    readonly worldmodel_predictEncoded: (a: number, b: number, c: any) => [number, number, number];
    readonly worldmodel_predictPrefixes: (a: number, b: any, c: any) => [number, number, number];
    readonly worldmodel_setNumerics: (a: number, b: any) => [number, number];
    readonly __wbindgen_malloc: (a: number, b: number) => number;
    readonly __wbindgen_realloc: (a: number, b: number, c: number, d: number) => number;
    readonly __wbindgen_free: (a: number, b: number, c: number) => void;
    readonly __wbindgen_exn_store: (a: number) => void;
    readonly __externref_table_alloc: () => number;
    readonly __wbindgen_externrefs: WebAssembly.Table;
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
