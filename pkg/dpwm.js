/* @ts-self-types="./dpwm.d.ts" */

/**
 * φ's codes of every prefix of one action sequence (`model.encodeActions`), for
 * `model.predictCoded`.
 */
export class EncodedActions {
    static __wrap(ptr) {
        const obj = Object.create(EncodedActions.prototype);
        HANDLES.set(obj, { klass: EncodedActions, ptr: ptr });
        EncodedActionsFinalization.register(obj, handle(obj, EncodedActions), obj);
        return obj;
    }
    __destroy_into_raw() {
        const ptr = release(this, EncodedActions);
        EncodedActionsFinalization.unregister(this);
        return ptr;
    }
    free() {
        const ptr = release(this, EncodedActions);
        EncodedActionsFinalization.unregister(this);
        if (ptr !== 0) wasm.__wbg_encodedactions_free(ptr, 0);
    }
    /**
     * `T`, the number of actions (the longest prefix) it holds.
     * @returns {number}
     */
    get length() {
        const ret = wasm.encodedactions_length(handle(this, EncodedActions));
        return ret >>> 0;
    }
}
if (Symbol.dispose) EncodedActions.prototype[Symbol.dispose] = EncodedActions.prototype.free;

/**
 * Observations through the model's encoder (`model.encode`), for `model.predictEncoded`.
 */
export class EncodedObservation {
    static __wrap(ptr) {
        const obj = Object.create(EncodedObservation.prototype);
        HANDLES.set(obj, { klass: EncodedObservation, ptr: ptr });
        EncodedObservationFinalization.register(obj, handle(obj, EncodedObservation), obj);
        return obj;
    }
    __destroy_into_raw() {
        const ptr = release(this, EncodedObservation);
        EncodedObservationFinalization.unregister(this);
        return ptr;
    }
    free() {
        const ptr = release(this, EncodedObservation);
        EncodedObservationFinalization.unregister(this);
        if (ptr !== 0) wasm.__wbg_encodedobservation_free(ptr, 0);
    }
    /**
     * The number of observations it holds.
     * @returns {number}
     */
    get length() {
        const ret = wasm.encodedobservation_length(handle(this, EncodedObservation));
        return ret >>> 0;
    }
}
if (Symbol.dispose) EncodedObservation.prototype[Symbol.dispose] = EncodedObservation.prototype.free;

/**
 * MPC over one world model for one episode at a time.
 */
export class Planner {
    static __wrap(ptr) {
        const obj = Object.create(Planner.prototype);
        HANDLES.set(obj, { klass: Planner, ptr: ptr });
        PlannerFinalization.register(obj, handle(obj, Planner), obj);
        return obj;
    }
    __destroy_into_raw() {
        const ptr = release(this, Planner);
        PlannerFinalization.unregister(this);
        return ptr;
    }
    free() {
        const ptr = release(this, Planner);
        PlannerFinalization.unregister(this);
        if (ptr !== 0) wasm.__wbg_planner_free(ptr, 0);
    }
    /**
     * `decide` with the plans scored on `rollout(state, plans, horizons)`: `plans` an Array of
     * `Float32Array`s of `horizon × actionDim` actions, `horizons` the steps to report; it
     * returns a `Float32Array` of every plan's raw states at those steps, plan by plan.
     * @param {Float32Array} state
     * @param {(state: Float32Array, plans: Float32Array[], horizons: Uint32Array) => Float32Array} rollout
     * @returns {Decision}
     */
    decideWith(state, rollout) {
        const ret = wasm.planner_decideWith(handle(this, Planner), state, rollout);
        if (ret[2]) {
            throw takeFromExternrefTable0(ret[1]);
        }
        return takeFromExternrefTable0(ret[0]);
    }
    /**
     * The next `replan` actions from the raw state `[qpos, qvel]` (a `Float32Array`):
     * `{ actions, plan, predictedReturn, evaluations }`, `actions` and `plan` `Float32Array`s.
     * @param {WorldModel} model
     * @param {Float32Array} state
     * @returns {Decision}
     */
    decide(model, state) {
        const ret = wasm.planner_decide(handle(this, Planner), handle(model, WorldModel), state);
        if (ret[2]) {
            throw takeFromExternrefTable0(ret[1]);
        }
        return takeFromExternrefTable0(ret[0]);
    }
    /**
     * The decision after the tells (`Decision`); the plan shifts for the next one.
     * @returns {Decision}
     */
    finish() {
        const ret = wasm.planner_finish(handle(this, Planner));
        if (ret[2]) {
            throw takeFromExternrefTable0(ret[1]);
        }
        return takeFromExternrefTable0(ret[0]);
    }
    /**
     * A planner for `task` (cheetah-run, hopper-hop, walker-run) over dynamics a JS function
     * computes (`decideWith`), e.g. the true simulator's rollouts.
     * @param {string} task
     * @param {PlanSettings | undefined} settings
     * @returns {Planner}
     */
    static forTask(task, settings) {
        const ptr0 = passStringToWasm0(task, wasm.__wbindgen_malloc, wasm.__wbindgen_realloc);
        const len0 = WASM_VECTOR_LEN;
        const ret = wasm.planner_forTask(ptr0, len0, settings);
        if (ret[2]) {
            throw takeFromExternrefTable0(ret[1]);
        }
        return Planner.__wrap(ret[0]);
    }
    /**
     * The steps ahead at which the planner reads a plan's states (`stride`-th, and the end).
     * @returns {Uint32Array}
     */
    get horizons() {
        const ret = wasm.planner_horizons(handle(this, Planner));
        var v1 = getArrayU32FromWasm0(ret[0], ret[1]).slice();
        wasm.__wbindgen_free(ret[0], ret[1] * 4, 4);
        return v1;
    }
    /**
     * A planner for `model` (a state model of cheetah-run, hopper-hop or walker-run).
     * `settings` names some of `samples`, `iterations`, `horizon`, `elites`, `noise`,
     * `minNoise`, `temperature`, `replan`, `stride`, `seed`; the others keep their defaults
     * (docs/planning.md). An unknown name or a value out of range throws, naming it.
     * @param {WorldModel} model
     * @param {PlanSettings | undefined} settings
     */
    constructor(model, settings) {
        const ret = wasm.planner_new(handle(model, WorldModel), settings);
        if (ret[2]) {
            throw takeFromExternrefTable0(ret[1]);
        }
        HANDLES.set(this, { klass: Planner, ptr: ret[0] });
        PlannerFinalization.register(this, handle(this, Planner), this);
        return this;
    }
    /**
     * The next iteration's candidate plans (ask), `samples` `Float32Array`s of `horizon ×
     * actionDim` actions: predict their states at `horizons` (e.g. over Web Workers, each with
     * its own model: `model.predictHorizons`) and hand them to `tell`; after `iterations` tells,
     * `finish` gives the decision. `decide` is the three in one call.
     * @returns {Float32Array[]}
     */
    propose() {
        const ret = wasm.planner_propose(handle(this, Planner));
        return ret;
    }
    /**
     * A new episode: the plan back to zeros, the random stream back to its seed.
     */
    reset() {
        wasm.planner_reset(handle(this, Planner));
    }
    /**
     * The settings in force, every one named.
     * @returns {PlanSettings}
     */
    get settings() {
        const ret = wasm.planner_settings(handle(this, Planner));
        if (ret[2]) {
            throw takeFromExternrefTable0(ret[1]);
        }
        return takeFromExternrefTable0(ret[0]);
    }
    /**
     * The proposed plans' raw states at `horizons`, plan by plan (tell): refits the plan
     * distribution to the best of them.
     * @param {Float32Array} states
     */
    tell(states) {
        const ret = wasm.planner_tell(handle(this, Planner), states);
        if (ret[1]) {
            throw takeFromExternrefTable0(ret[0]);
        }
    }
}
if (Symbol.dispose) Planner.prototype[Symbol.dispose] = Planner.prototype.free;

/**
 * A trained world model. Every method throws an `Error` naming the problem on bad input (wrong
 * type or length, a value out of range, a call over the limits, a freed object: docs/reliability.md),
 * and the model stays usable.
 */
export class WorldModel {
    static __wrap(ptr) {
        const obj = Object.create(WorldModel.prototype);
        HANDLES.set(obj, { klass: WorldModel, ptr: ptr });
        WorldModelFinalization.register(obj, handle(obj, WorldModel), obj);
        return obj;
    }
    __destroy_into_raw() {
        const ptr = release(this, WorldModel);
        WorldModelFinalization.unregister(this);
        return ptr;
    }
    free() {
        const ptr = release(this, WorldModel);
        WorldModelFinalization.unregister(this);
        if (ptr !== 0) wasm.__wbg_worldmodel_free(ptr, 0);
    }
    /**
     * φ's codes of every prefix of one action sequence, computed in one pass, for
     * `predictCoded`: many predictions along one sequence (a replay) then cost `g` and `D`
     * alone, whatever their `K`. A DPWM with a causal φ only (the CPU recipe's).
     * @param {Actions} actions
     * @returns {EncodedActions}
     */
    encodeActions(actions) {
        const ret = wasm.worldmodel_encodeActions(handle(this, WorldModel), actions);
        if (ret[2]) {
            throw takeFromExternrefTable0(ret[1]);
        }
        return EncodedActions.__wrap(ret[0]);
    }
    /**
     * `E(o)` for one observation or several back to back, computed once for repeated predictions
     * (`predictEncoded`): a replay or a planner that queries the same start again and again.
     * @param {Observation} obs
     * @returns {EncodedObservation}
     */
    encode(obs) {
        const ret = wasm.worldmodel_encode(handle(this, WorldModel), obs);
        if (ret[2]) {
            throw takeFromExternrefTable0(ret[1]);
        }
        return EncodedObservation.__wrap(ret[0]);
    }
    /**
     * Loads a `.safetensors` weights file written by `dpwm train`, from its bytes (a
     * `Uint8Array`, e.g. a Node `Buffer`, or an `ArrayBuffer`).
     * @param {Uint8Array | ArrayBuffer} bytes
     * @returns {WorldModel}
     */
    static fromBytes(bytes) {
        const ret = wasm.worldmodel_fromBytes(bytes);
        if (ret[2]) {
            throw takeFromExternrefTable0(ret[1]);
        }
        return WorldModel.__wrap(ret[0]);
    }
    /**
     * The model's metadata as a plain object.
     * @returns {ModelInfo}
     */
    get info() {
        const ret = wasm.worldmodel_info(handle(this, WorldModel));
        if (ret[2]) {
            throw takeFromExternrefTable0(ret[1]);
        }
        return takeFromExternrefTable0(ret[0]);
    }
    /**
     * How predictions multiply: `"exact"` (the default): the same bits as the native crate gives
     * in exact mode, on every CPU, and as fast as `"fast"` in wasm; or `"fast"`, the kernels a
     * native build picks by speed (docs/numerics.md).
     * @returns {Numerics}
     */
    get numerics() {
        let deferred1_0;
        let deferred1_1;
        try {
            const ret = wasm.worldmodel_numerics(handle(this, WorldModel));
            deferred1_0 = ret[0];
            deferred1_1 = ret[1];
            return getStringFromWasm0(ret[0], ret[1]);
        } finally {
            wasm.__wbindgen_free(deferred1_0, deferred1_1, 1);
        }
    }
    /**
     * `B` endpoint predictions in one batched pass (e.g. candidate plans): `obs` is one
     * observation shared by every sequence (encoded once) or `B` of them back to back,
     * `sequences` an array of `B` action sequences (lengths may differ). Returns the `B`
     * predictions back to back.
     * @param {Observation} obs
     * @param {Array<Actions>} sequences
     * @returns {Prediction}
     */
    predictBatch(obs, sequences) {
        const ret = wasm.worldmodel_predictBatch(handle(this, WorldModel), obs, sequences);
        if (ret[2]) {
            throw takeFromExternrefTable0(ret[1]);
        }
        return takeFromExternrefTable0(ret[0]);
    }
    /**
     * The prediction after the first `k` actions of `codes` from one encoded observation:
     * `predictEncoded(encoded, actions.subarray(0, k · step))`'s values (in exact numerics its
     * bits).
     * @param {EncodedObservation} encoded
     * @param {EncodedActions} codes
     * @param {number} k
     * @returns {Prediction}
     */
    predictCoded(encoded, codes, k) {
        const ret = wasm.worldmodel_predictCoded(handle(this, WorldModel), handle(encoded, EncodedObservation), handle(codes, EncodedActions), k);
        if (ret[2]) {
            throw takeFromExternrefTable0(ret[1]);
        }
        return takeFromExternrefTable0(ret[0]);
    }
    /**
     * `predict` (one action sequence) or `predictBatch` (an array of them) from `encode`'s
     * result: one encoded observation shared by every sequence, or one per sequence. The same
     * values as `predict` / `predictBatch`, without running `E` again.
     * @param {EncodedObservation} encoded
     * @param {Actions | Array<Actions>} actions
     * @returns {Prediction}
     */
    predictEncoded(encoded, actions) {
        const ret = wasm.worldmodel_predictEncoded(handle(this, WorldModel), handle(encoded, EncodedObservation), actions);
        if (ret[2]) {
            throw takeFromExternrefTable0(ret[1]);
        }
        return takeFromExternrefTable0(ret[0]);
    }
    /**
     * For one observation and `B` action sequences of one length `T`, the predictions after
     * each of `horizons` steps (`1..=T`), `B × horizons.length` back to back, sequence by
     * sequence: a plan's states as the planner scores them (`planner.propose` / `tell`).
     * @param {Observation} obs
     * @param {Array<Actions>} sequences
     * @param {Uint32Array | number[]} horizons
     * @returns {Prediction}
     */
    predictHorizons(obs, sequences, horizons) {
        const ptr0 = passArray32ToWasm0(horizons, wasm.__wbindgen_malloc);
        const len0 = WASM_VECTOR_LEN;
        const ret = wasm.worldmodel_predictHorizons(handle(this, WorldModel), obs, sequences, ptr0, len0);
        if (ret[2]) {
            throw takeFromExternrefTable0(ret[1]);
        }
        return takeFromExternrefTable0(ret[0]);
    }
    /**
     * Predictions for every prefix `1..=T` of `actions`, each an independent query from `obs`,
     * back to back (`T` states, or `T` RGBA frames).
     * @param {Observation} obs
     * @param {Actions} actions
     * @returns {Prediction}
     */
    predictPrefixes(obs, actions) {
        const ret = wasm.worldmodel_predictPrefixes(handle(this, WorldModel), obs, actions);
        if (ret[2]) {
            throw takeFromExternrefTable0(ret[1]);
        }
        return takeFromExternrefTable0(ret[0]);
    }
    /**
     * One endpoint prediction `o_{t+K}` from `obs` and `K` actions. States come back as a
     * `Float32Array`; frames as `H×W×4` RGBA bytes (`Uint8ClampedArray`, for `ImageData`).
     * @param {Observation} obs
     * @param {Actions} actions
     * @returns {Prediction}
     */
    predict(obs, actions) {
        const ret = wasm.worldmodel_predict(handle(this, WorldModel), obs, actions);
        if (ret[2]) {
            throw takeFromExternrefTable0(ret[1]);
        }
        return takeFromExternrefTable0(ret[0]);
    }
    /**
     * Draws a Pong model's predicted ball whole where its head's presence reaches `sharp`, not
     * at all below (0: as trained, the squared error's faint hedge; `model.ball_sharp`):
     * for play, where a visitor wants a ball rather than the error's best guess. Refused by
     * name for a model without a ball head or `sharp` outside `[0, 1)`. An encoding made
     * before is refused after (this model's fingerprint changes with it).
     * @param {number} sharp
     */
    setBallSharp(sharp) {
        const ret = wasm.worldmodel_setBallSharp(handle(this, WorldModel), sharp);
        if (ret[1]) {
            throw takeFromExternrefTable0(ret[0]);
        }
    }
    /**
     * Sets `numerics`: `"fast"` or `"exact"`.
     * @param {Numerics} mode
     */
    setNumerics(mode) {
        const ret = wasm.worldmodel_setNumerics(handle(this, WorldModel), mode);
        if (ret[1]) {
            throw takeFromExternrefTable0(ret[0]);
        }
    }
}
if (Symbol.dispose) WorldModel.prototype[Symbol.dispose] = WorldModel.prototype.free;

/**
 * Whether this frame shows the ball in flight, away from the walls (`dpwm::objects::in_flight`):
 * where two such frames give the ball's velocity, the Pong page's play re-anchors early.
 * @param {Uint8Array | Uint8ClampedArray} frame
 * @param {number} height
 * @param {number} width
 * @returns {boolean}
 */
export function ballInFlight(frame, height, width) {
    const ret = wasm.ballInFlight(frame, height, width);
    if (ret[2]) {
        throw takeFromExternrefTable0(ret[1]);
    }
    return ret[0] !== 0;
}

/**
 * The action (ALE Pong's: 0 no-op, 2 up, 3 down) that moves the agent's paddle towards the ball
 * this frame shows, as the datasets' `chase-ball` player does (`dpwm::objects::chase`): a player
 * for the model's imagined frames.
 * @param {Uint8Array | Uint8ClampedArray} frame
 * @param {number} height
 * @param {number} width
 * @returns {number}
 */
export function chaseBall(frame, height, width) {
    const ret = wasm.chaseBall(frame, height, width);
    if (ret[2]) {
        throw takeFromExternrefTable0(ret[1]);
    }
    return ret[0];
}

/**
 * Pong's objects in a predicted frame against the true one (`dpwm::objects`): the paddles' `|Δy|`
 * (px) and row IoU, and the ball's distance (`-1`: not drawn); `null` where the true frame lacks
 * the object. Frames as `height × width` RGB or RGBA bytes.
 * @param {Uint8Array | Uint8ClampedArray} pred
 * @param {Uint8Array | Uint8ClampedArray} truth
 * @param {number} height
 * @param {number} width
 * @returns {ObjectScores}
 */
export function compareObjects(pred, truth, height, width) {
    const ret = wasm.compareObjects(pred, truth, height, width);
    if (ret[2]) {
        throw takeFromExternrefTable0(ret[1]);
    }
    return takeFromExternrefTable0(ret[0]);
}

/**
 * Pong's objects in one frame (`dpwm::objects`, as `compareObjects` finds them): each paddle's
 * centre row and the ball's centre `[row, column]` (px), `null` where the frame shows none — e.g.
 * in a frame the model imagined. A frame as `height × width` RGB or RGBA bytes.
 * @param {Uint8Array | Uint8ClampedArray} frame
 * @param {number} height
 * @param {number} width
 * @returns {ObjectPlaces}
 */
export function locateObjects(frame, height, width) {
    const ret = wasm.locateObjects(frame, height, width);
    if (ret[2]) {
        throw takeFromExternrefTable0(ret[1]);
    }
    return takeFromExternrefTable0(ret[0]);
}

/**
 * Whether this module is the relaxed-SIMD build (`dpwm_relaxed_bg.wasm`, which `wasmFile()`
 * picks where the engine has relaxed SIMD): fast numerics then multiply-add in one instruction,
 * fused where the CPU has FMA. Exact numerics never use it.
 * @returns {boolean}
 */
export function relaxedSimd() {
    const ret = wasm.relaxedSimd();
    return ret !== 0;
}

/**
 * dm_control's reward of one raw state `[qpos, qvel]` of `task` (cheetah-run, hopper-hop,
 * walker-run): what the planner scores predicted states by.
 * @param {string} task
 * @param {Float32Array} state
 * @returns {number}
 */
export function taskReward(task, state) {
    const ptr0 = passStringToWasm0(task, wasm.__wbindgen_malloc, wasm.__wbindgen_realloc);
    const len0 = WASM_VECTOR_LEN;
    const ret = wasm.taskReward(ptr0, len0, state);
    if (ret[2]) {
        throw takeFromExternrefTable0(ret[1]);
    }
    return ret[0];
}
function __wbg_get_imports() {
    const import0 = {
        __proto__: null,
        __wbg_Error_208446807d0d1e30: function(arg0, arg1) {
            const ret = Error(getStringFromWasm0(arg0, arg1));
            return ret;
        },
        __wbg_String_8564e559799eccda: function(arg0, arg1) {
            const ret = String(arg1);
            const ptr1 = passStringToWasm0(ret, wasm.__wbindgen_malloc, wasm.__wbindgen_realloc);
            const len1 = WASM_VECTOR_LEN;
            getDataViewMemory0().setInt32((arg0 >>> 0) + 4 * 1, len1, true);
            getDataViewMemory0().setInt32((arg0 >>> 0) + 4 * 0, ptr1, true);
        },
        __wbg___wbindgen_boolean_get_4f1baf9a00be3c74: function(arg0) {
            const v = arg0;
            const ret = typeof(v) === 'boolean' ? v : undefined;
            return isLikeNone(ret) ? 0xFFFFFF : ret ? 1 : 0;
        },
        __wbg___wbindgen_debug_string_f249a2a76caa9a55: function(arg0, arg1) {
            const ret = debugString(arg1);
            const ptr1 = passStringToWasm0(ret, wasm.__wbindgen_malloc, wasm.__wbindgen_realloc);
            const len1 = WASM_VECTOR_LEN;
            getDataViewMemory0().setInt32((arg0 >>> 0) + 4 * 1, len1, true);
            getDataViewMemory0().setInt32((arg0 >>> 0) + 4 * 0, ptr1, true);
        },
        __wbg___wbindgen_is_function_741ff2bb612836f5: function(arg0) {
            const ret = typeof(arg0) === 'function';
            return ret;
        },
        __wbg___wbindgen_is_null_c22311b1cc228e3a: function(arg0) {
            const ret = arg0 === null;
            return ret;
        },
        __wbg___wbindgen_is_string_fc456fee5d3317de: function(arg0) {
            const ret = typeof(arg0) === 'string';
            return ret;
        },
        __wbg___wbindgen_is_undefined_be5b34249ff1fc15: function(arg0) {
            const ret = arg0 === undefined;
            return ret;
        },
        __wbg___wbindgen_number_get_934b640d0889af78: function(arg0, arg1) {
            const obj = arg1;
            const ret = typeof(obj) === 'number' ? obj : undefined;
            getDataViewMemory0().setFloat64((arg0 >>> 0) + 8 * 1, isLikeNone(ret) ? 0 : ret, true);
            getDataViewMemory0().setInt32((arg0 >>> 0) + 4 * 0, !isLikeNone(ret), true);
        },
        __wbg___wbindgen_string_get_7ce8eee7fd327545: function(arg0, arg1) {
            const obj = arg1;
            const ret = typeof(obj) === 'string' ? obj : undefined;
            var ptr1 = isLikeNone(ret) ? 0 : passStringToWasm0(ret, wasm.__wbindgen_malloc, wasm.__wbindgen_realloc);
            var len1 = WASM_VECTOR_LEN;
            getDataViewMemory0().setInt32((arg0 >>> 0) + 4 * 1, len1, true);
            getDataViewMemory0().setInt32((arg0 >>> 0) + 4 * 0, ptr1, true);
        },
        __wbg___wbindgen_throw_4c88d8bf264fd984: function(arg0, arg1) {
            const m = getStringFromWasm0(arg0, arg1); throw new Error(RUNTIME_MESSAGES[m] ?? m);
        },
        __wbg_call_275b78b3b6520b92: function() { return handleError(function (arg0, arg1, arg2, arg3, arg4) {
            const ret = arg0.call(arg1, arg2, arg3, arg4);
            return ret;
        }, arguments); },
        __wbg_call_40b008ba32f73991: function() { return handleError(function (arg0, arg1) {
            const ret = arg0.call(arg1);
            return ret;
        }, arguments); },
        __wbg_call_a410eb4b59ed5965: function() { return handleError(function (arg0, arg1, arg2) {
            const ret = arg0.call(arg1, arg2);
            return ret;
        }, arguments); },
        __wbg_entries_7bb1459bd9b5c2b9: function(arg0) {
            const ret = Object.entries(arg0);
            return ret;
        },
        __wbg_getOwnPropertyDescriptor_bde8c48ab22edbff: function() { return handleError(function (arg0, arg1) {
            const ret = Reflect.getOwnPropertyDescriptor(arg0, arg1);
            return ret;
        }, arguments); },
        __wbg_getPrototypeOf_684ea783c7170e41: function(arg0) {
            const ret = Object.getPrototypeOf(arg0);
            return ret;
        },
        __wbg_getRandomValues_2dd18d196cda08aa: function() { return handleError(function (arg0, arg1) {
            globalThis.crypto.getRandomValues(getArrayU8FromWasm0(arg0, arg1));
        }, arguments); },
        __wbg_get_2080c49015e35254: function() { return handleError(function (arg0, arg1) {
            const ret = Reflect.get(arg0, arg1);
            return ret;
        }, arguments); },
        __wbg_get_bb8b6b35041e00c9: function() { return handleError(function (arg0, arg1) {
            const ret = Reflect.get(arg0, arg1 >>> 0);
            return ret;
        }, arguments); },
        __wbg_instanceof_ArrayBuffer_12cdaa4161423e6b: function(arg0) {
            let result;
            try {
                result = arg0 instanceof ArrayBuffer;
            } catch (_) {
                result = false;
            }
            const ret = result;
            return ret;
        },
        __wbg_instanceof_Array_ff00140877e0a911: function(arg0) {
            let result;
            try {
                result = arg0 instanceof Array;
            } catch (_) {
                result = false;
            }
            const ret = result;
            return ret;
        },
        __wbg_instanceof_Error_74e3cca0c4a69161: function(arg0) {
            let result;
            try {
                result = arg0 instanceof Error;
            } catch (_) {
                result = false;
            }
            const ret = result;
            return ret;
        },
        __wbg_instanceof_Float32Array_94718abab7dc1d7f: function(arg0) {
            let result;
            try {
                result = arg0 instanceof Float32Array;
            } catch (_) {
                result = false;
            }
            const ret = result;
            return ret;
        },
        __wbg_instanceof_Object_97e16a01fd368661: function(arg0) {
            let result;
            try {
                result = arg0 instanceof Object;
            } catch (_) {
                result = false;
            }
            const ret = result;
            return ret;
        },
        __wbg_instanceof_Uint8Array_d7aeb0dcb3108fea: function(arg0) {
            let result;
            try {
                result = arg0 instanceof Uint8Array;
            } catch (_) {
                result = false;
            }
            const ret = result;
            return ret;
        },
        __wbg_instanceof_Uint8ClampedArray_9fe0171273992aa0: function(arg0) {
            let result;
            try {
                result = arg0 instanceof Uint8ClampedArray;
            } catch (_) {
                result = false;
            }
            const ret = result;
            return ret;
        },
        __wbg_new_13de428334042d26: function(arg0) {
            const ret = new Uint8Array(arg0);
            return ret;
        },
        __wbg_new_37eb45aaf5eeb820: function() {
            const ret = new Array();
            return ret;
        },
        __wbg_new_cd4348290afae586: function() {
            const ret = new Object();
            return ret;
        },
        __wbg_new_from_slice_3512352010266e02: function(arg0, arg1) {
            const ret = new Uint32Array(getArrayU32FromWasm0(arg0, arg1));
            return ret;
        },
        __wbg_new_from_slice_355c10c5d8f2addb: function(arg0, arg1) {
            const ret = new Float32Array(getArrayF32FromWasm0(arg0, arg1));
            return ret;
        },
        __wbg_new_from_slice_c7cf3126a626653c: function(arg0, arg1) {
            const ret = new Uint8ClampedArray(getArrayU8FromWasm0(arg0, arg1));
            return ret;
        },
        __wbg_new_with_length_01b143a7e5dd5a3e: function(arg0) {
            const ret = new Uint8Array(arg0 >>> 0);
            return ret;
        },
        __wbg_push_c9f4893fc209f768: function(arg0, arg1) {
            const ret = arg0.push(arg1);
            return ret;
        },
        __wbg_set_2793479888329cb6: function() { return handleError(function (arg0, arg1, arg2) {
            const ret = Reflect.set(arg0, arg1, arg2);
            return ret;
        }, arguments); },
        __wbg_set_d2d33b52458e984a: function(arg0, arg1, arg2) {
            arg0[arg1 >>> 0] = arg2;
        },
        __wbg_set_e4b9a833d288759a: function(arg0, arg1, arg2) {
            arg0[arg1] = arg2;
        },
        __wbg_slice_984d22ab53865879: function(arg0, arg1) {
            const ret = arg1.slice();
            const ptr1 = passArrayJsValueToWasm0(ret, wasm.__wbindgen_malloc);
            const len1 = WASM_VECTOR_LEN;
            getDataViewMemory0().setInt32((arg0 >>> 0) + 4 * 1, len1, true);
            getDataViewMemory0().setInt32((arg0 >>> 0) + 4 * 0, ptr1, true);
        },
        __wbg_stringify_0a0fbf2ef722380a: function() { return handleError(function (arg0) {
            const ret = JSON.stringify(arg0);
            return ret;
        }, arguments); },
        __wbindgen_generic_0000000000000001: function(arg0) {
            // Cast intrinsic for `F64 -> Externref`.
            const ret = arg0;
            return ret;
        },
        __wbindgen_generic_0000000000000002: function(arg0, arg1) {
            // Cast intrinsic for `Ref(Slice(F32)) -> NamedExternref("Float32Array")`.
            const ret = getArrayF32FromWasm0(arg0, arg1);
            return ret;
        },
        __wbindgen_generic_0000000000000003: function(arg0, arg1) {
            // Cast intrinsic for `Ref(Slice(U8)) -> NamedExternref("Uint8Array")`.
            const ret = getArrayU8FromWasm0(arg0, arg1);
            return ret;
        },
        __wbindgen_generic_0000000000000004: function(arg0, arg1) {
            // Cast intrinsic for `Ref(String) -> Externref`.
            const ret = getStringFromWasm0(arg0, arg1);
            return ret;
        },
        __wbindgen_generic_0000000000000005: function(arg0) {
            // Cast intrinsic for `U64 -> Externref`.
            const ret = BigInt.asUintN(64, arg0);
            return ret;
        },
        __wbindgen_init_externref_table: function() {
            const table = wasm.__wbindgen_externrefs;
            table.set(0, undefined);
            table.set(1024, undefined);
            table.set(1025, null);
            table.set(1026, true);
            table.set(1027, false);
        },
    };
    return {
        __proto__: null,
        "./dpwm_bg.js": import0,
    };
}

const EncodedActionsFinalization = (typeof FinalizationRegistry === 'undefined')
    ? { register: () => {}, unregister: () => {} }
    : new FinalizationRegistry(ptr => wasm.__wbg_encodedactions_free(ptr, 1));
const EncodedObservationFinalization = (typeof FinalizationRegistry === 'undefined')
    ? { register: () => {}, unregister: () => {} }
    : new FinalizationRegistry(ptr => wasm.__wbg_encodedobservation_free(ptr, 1));
const PlannerFinalization = (typeof FinalizationRegistry === 'undefined')
    ? { register: () => {}, unregister: () => {} }
    : new FinalizationRegistry(ptr => wasm.__wbg_planner_free(ptr, 1));
const WorldModelFinalization = (typeof FinalizationRegistry === 'undefined')
    ? { register: () => {}, unregister: () => {} }
    : new FinalizationRegistry(ptr => wasm.__wbg_worldmodel_free(ptr, 1));

function addToExternrefTable0(obj) {
    const idx = wasm.__externref_table_alloc();
    wasm.__wbindgen_externrefs.set(idx, obj);
    return idx;
}

function _assertClass(instance, klass) {
    if (!(instance instanceof klass)) {
        throw new Error(`expected instance of ${klass.name}`);
    }
}

function debugString(val) {
    switch (typeof val) {
        // primitive types
        case 'number':
        case 'boolean':
        case 'undefined':
        return `${val}`;
        case 'string':
        return JSON.stringify(val);
        case 'bigint':
        return `${val}n`;
        case 'symbol':
        return val.description !== undefined
            ? `Symbol(${val.description})`
            : 'Symbol';
        case 'function':
        return typeof val.name === 'string' && val.name !== ''
            ? `Function(${val.name})`
            : 'Function';
        case 'object': {
            if (val === null) {
                return 'null';
            }
            // objects
            if (Array.isArray(val)) {
                return '[' + Array.from(val, debugString).join(', ') + ']';
            }
            // errors
            if (val instanceof Error) {
                return `${val.name}: ${val.message}\n${val.stack}`;
            }

            const toStringOutput = toString.call(val);
            // Test for built-in
            const className = /\[object ([^\]]+)\]/.exec(toStringOutput)?.[1];

            // Failed to match the standard '[object ClassName]'
            if (className === undefined) {
                return toStringOutput;
            }
            if (className === 'Object') {
                // we're a user defined class or Object
                // JSON.stringify avoids problems with cycles, and is generally much
                // easier than looping through ownProperties of `val`.
                try {
                    return 'Object(' + JSON.stringify(val) + ')';
                } catch (_) {
                    return 'Object';
                }
            }
            // TODO we could test for more things here, like `Set`s and `Map`s.
            return className;
        }
        // Per MDN: 'This list of values is exhaustive.'
        // https://developer.mozilla.org/en-US/docs/Web/JavaScript/Reference/Operators/typeof#description
    }
}

function getArrayF32FromWasm0(ptr, len) {
    ptr = ptr >>> 0;
    return getFloat32ArrayMemory0().subarray(ptr / 4, ptr / 4 + len);
}

function getArrayU32FromWasm0(ptr, len) {
    ptr = ptr >>> 0;
    return getUint32ArrayMemory0().subarray(ptr / 4, ptr / 4 + len);
}

function getArrayU8FromWasm0(ptr, len) {
    ptr = ptr >>> 0;
    return getUint8ArrayMemory0().subarray(ptr / 1, ptr / 1 + len);
}

let cachedDataViewMemory0 = null;
function getDataViewMemory0() {
    if (cachedDataViewMemory0 === null || cachedDataViewMemory0.buffer.detached === true || (cachedDataViewMemory0.buffer.detached === undefined && cachedDataViewMemory0.buffer !== wasm.memory.buffer)) {
        cachedDataViewMemory0 = new DataView(wasm.memory.buffer);
    }
    return cachedDataViewMemory0;
}

let cachedFloat32ArrayMemory0 = null;
function getFloat32ArrayMemory0() {
    if (cachedFloat32ArrayMemory0 === null || cachedFloat32ArrayMemory0.byteLength === 0) {
        cachedFloat32ArrayMemory0 = new Float32Array(wasm.memory.buffer);
    }
    return cachedFloat32ArrayMemory0;
}

function getStringFromWasm0(ptr, len) {
    ptr = ptr >>> 0;
    return decodeText(getUint8ArrayMemory0().subarray(ptr, ptr + len));
}

let cachedUint32ArrayMemory0 = null;
function getUint32ArrayMemory0() {
    if (cachedUint32ArrayMemory0 === null || cachedUint32ArrayMemory0.byteLength === 0) {
        cachedUint32ArrayMemory0 = new Uint32Array(wasm.memory.buffer);
    }
    return cachedUint32ArrayMemory0;
}

let cachedUint8ArrayMemory0 = null;
function getUint8ArrayMemory0() {
    if (cachedUint8ArrayMemory0 === null || cachedUint8ArrayMemory0.byteLength === 0) {
        cachedUint8ArrayMemory0 = new Uint8Array(wasm.memory.buffer);
    }
    return cachedUint8ArrayMemory0;
}

function handleError(f, args) {
    try {
        return f.apply(this, args);
    } catch (e) {
        const idx = addToExternrefTable0(e);
        wasm.__wbindgen_exn_store(idx);
    }
}

function isLikeNone(x) {
    return x === undefined || x === null;
}

function passArray32ToWasm0(arg, malloc) {
    const ptr = malloc(arg.length * 4, 4) >>> 0;
    getUint32ArrayMemory0().set(arg, ptr / 4);
    WASM_VECTOR_LEN = arg.length;
    return ptr;
}

function passArrayJsValueToWasm0(array, malloc) {
    const ptr = malloc(array.length * 4, 4) >>> 0;
    for (let i = 0; i < array.length; i++) {
        const add = addToExternrefTable0(array[i]);
        getDataViewMemory0().setUint32(ptr + 4 * i, add, true);
    }
    WASM_VECTOR_LEN = array.length;
    return ptr;
}

function passStringToWasm0(arg, malloc, realloc) {
    if (realloc === undefined) {
        const buf = cachedTextEncoder.encode(arg);
        const ptr = malloc(buf.length, 1) >>> 0;
        getUint8ArrayMemory0().subarray(ptr, ptr + buf.length).set(buf);
        WASM_VECTOR_LEN = buf.length;
        return ptr;
    }

    let len = arg.length;
    let ptr = malloc(len, 1) >>> 0;

    const mem = getUint8ArrayMemory0();

    let offset = 0;

    for (; offset < len; offset++) {
        const code = arg.charCodeAt(offset);
        if (code > 0x7F) break;
        mem[ptr + offset] = code;
    }
    if (offset !== len) {
        if (offset !== 0) {
            arg = arg.slice(offset);
        }
        ptr = realloc(ptr, len, len = offset + arg.length * 3, 1) >>> 0;
        const view = getUint8ArrayMemory0().subarray(ptr + offset, ptr + len);
        const ret = cachedTextEncoder.encodeInto(arg, view);

        offset += ret.written;
        ptr = realloc(ptr, len, offset, 1) >>> 0;
    }

    WASM_VECTOR_LEN = offset;
    return ptr;
}

function takeFromExternrefTable0(idx) {
    const value = wasm.__wbindgen_externrefs.get(idx);
    wasm.__externref_table_dealloc(idx);
    return value;
}

let cachedTextDecoder = new TextDecoder('utf-8', { ignoreBOM: true });
cachedTextDecoder.decode();
const MAX_SAFARI_DECODE_BYTES = 2146435072;
let numBytesDecoded = 0;
function decodeText(bytes) {
    numBytesDecoded += bytes.length;
    if (numBytesDecoded >= MAX_SAFARI_DECODE_BYTES) {
        cachedTextDecoder = new TextDecoder('utf-8', { ignoreBOM: true });
        cachedTextDecoder.decode();
        numBytesDecoded = bytes.length;
    }
    return cachedTextDecoder.decode(bytes);
}

const cachedTextEncoder = new TextEncoder();

if (!('encodeInto' in cachedTextEncoder)) {
    cachedTextEncoder.encodeInto = function (arg, view) {
        const buf = cachedTextEncoder.encode(arg);
        view.set(buf);
        return {
            read: arg.length,
            written: buf.length
        };
    };
}

let WASM_VECTOR_LEN = 0;

let wasmModule, wasmInstance, wasm;
function __wbg_finalize_init(instance, module) {
    wasmInstance = instance;
    wasm = instance.exports;
    wasmModule = module;
    cachedDataViewMemory0 = null;
    cachedFloat32ArrayMemory0 = null;
    cachedUint32ArrayMemory0 = null;
    cachedUint8ArrayMemory0 = null;
    wasm.__wbindgen_start();
    return wasm;
}

async function __wbg_load(module, imports) {
    if (typeof Response === 'function' && module instanceof Response) {
        if (!module.ok) {
            throw new Error(`failed to fetch Wasm: ${module.status} ${module.statusText} fetching '${module.url}'`);
        }

        if (typeof WebAssembly.instantiateStreaming === 'function') {
            try {
                return await WebAssembly.instantiateStreaming(module, imports);
            } catch (e) {
                const validResponse = expectedResponseType(module.type);

                if (validResponse && module.headers.get('Content-Type') !== 'application/wasm') {
                    console.warn("`WebAssembly.instantiateStreaming` failed because your server does not serve Wasm with `application/wasm` MIME type. Falling back to `WebAssembly.instantiate` which is slower. Original error:\n", e);

                } else { throw e; }
            }
        }

        const bytes = await module.arrayBuffer();
        return await WebAssembly.instantiate(bytes, imports);
    } else {
        const instance = await WebAssembly.instantiate(module, imports);

        if (instance instanceof WebAssembly.Instance) {
            return { instance, module };
        } else {
            return instance;
        }
    }

    function expectedResponseType(type) {
        switch (type) {
            case 'basic': case 'cors': case 'default': return true;
        }
        return false;
    }
}

function initSync(module) {
    if (wasm !== undefined) return wasm;


    if (module !== undefined) {
        if (Object.getPrototypeOf(module) === Object.prototype) {
            ({module} = module)
        } else {
            console.warn('using deprecated parameters for `initSync()`; pass a single object instead')
        }
    }

    const imports = __wbg_get_imports();
    if (!(module instanceof WebAssembly.Module)) {
        module = new WebAssembly.Module(module);
    }
    const instance = new WebAssembly.Instance(module, imports);
    return __wbg_finalize_init(instance, module);
}

let __wbg_init_promise;
async function __wbg_init(module_or_path) {
    if (wasm !== undefined) return wasm;
    if (__wbg_init_promise === undefined) {
        __wbg_init_promise = __wbg_init_once(module_or_path);
        __wbg_init_promise.catch(() => { __wbg_init_promise = undefined; });
    }
    return __wbg_init_promise;
}

async function __wbg_init_once(module_or_path) {

    if (module_or_path !== undefined) {
        if (Object.getPrototypeOf(module_or_path) === Object.prototype) {
            ({module_or_path} = module_or_path)
        } else {
            console.warn('using deprecated parameters for the initialization function; pass a single object instead')
        }
    }

    if (module_or_path === undefined) {
        module_or_path = new URL(wasmFile(), import.meta.url);
    }
    const imports = __wbg_get_imports();

    if (typeof module_or_path === 'string' || (typeof Request === 'function' && module_or_path instanceof Request) || (typeof URL === 'function' && module_or_path instanceof URL)) {
        module_or_path = fetch(module_or_path);
    }

    const { instance, module } = await __wbg_load(await module_or_path, imports);

    return __wbg_finalize_init(instance, module);
}

export { initSync, __wbg_init as default };

const RUNTIME_MESSAGES = {
    "null pointer passed to rust": "this object was freed (free() was called on it): it cannot be used any more",
    "recursive use of an object detected which would lead to unsafe aliasing in rust": "this object is in use by a call that has not returned",
    "attempted to take ownership of Rust value while it was borrowed": "this object is in use by a call that has not returned: free() it afterwards",
};

const RELAXED_SIMD_PROBE = new Uint8Array([0, 97, 115, 109, 1, 0, 0, 0, 1, 8, 1, 96, 3, 123, 123, 123, 1, 123, 3, 2, 1, 0, 10, 13, 1, 11, 0, 32, 0, 32, 1, 32, 2, 253, 133, 2, 11]);

/**
 * The module for this engine: `dpwm_relaxed_bg.wasm` where it validates wasm's relaxed SIMD
 * (fast numerics then multiply-add in one instruction), `dpwm_bg.wasm` elsewhere. `init()`
 * fetches it; hand its bytes to `init` where there is no fetch (Node).
 * @returns {"dpwm_bg.wasm" | "dpwm_relaxed_bg.wasm"}
 */
export function wasmFile() {
    return WebAssembly.validate(RELAXED_SIMD_PROBE) ? "dpwm_relaxed_bg.wasm" : "dpwm_bg.wasm";
}

/** Each object's pointer into wasm memory (scripts/pkg-handles.mjs): out of user code's reach. */
const HANDLES = new WeakMap();

/** `name` with its article: "a WorldModel", "an EncodedObservation". */
const an = (name) => `${/^[AEIOU]/.test(name) ? "an" : "a"} ${name}`;

function what(obj) {
    const h = (typeof obj === "object" && obj !== null) ? HANDLES.get(obj) : undefined;
    if (h !== undefined) return an(h.klass.name);
    if (obj === null || obj === undefined) return String(obj);
    return typeof obj === "object" ? "an object dpwm did not make" : `the ${typeof obj} ${String(obj)}`;
}

/** `obj`'s pointer, if dpwm made it as a `klass` and it is not freed. */
function handle(obj, klass) {
    const h = (typeof obj === "object" && obj !== null) ? HANDLES.get(obj) : undefined;
    if (h === undefined || h.klass !== klass) throw new Error(`expected ${an(klass.name)} made by dpwm, got ${what(obj)}`);
    if (h.ptr === 0) throw new Error("this object was freed (free() was called on it): it cannot be used any more");
    return h.ptr;
}

/** `obj`'s pointer, which it gives up (0 when it was freed already: free() again is a no-op). */
function release(obj, klass) {
    const h = (typeof obj === "object" && obj !== null) ? HANDLES.get(obj) : undefined;
    if (h === undefined || h.klass !== klass) throw new Error(`free: expected ${an(klass.name)} made by dpwm, got ${what(obj)}`);
    const ptr = h.ptr;
    h.ptr = 0;
    return ptr;
}
