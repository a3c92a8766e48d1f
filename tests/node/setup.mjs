// Loads the package exactly as a Node user does (README): the bytes of the module this engine
// takes (`wasmFile()`: the relaxed-SIMD build where Node has relaxed SIMD) from disk.
import { readFile } from "node:fs/promises";
import init, { WorldModel, Planner, compareObjects, locateObjects, chaseBall, ballInFlight, taskReward, relaxedSimd, wasmFile } from "dpwm";

const wasm = await init({ module_or_path: await readFile(new URL(import.meta.resolve(`dpwm/${wasmFile()}`))) });
/** The module's linear memory (its size shows what calls keep). */
export const memory = wasm.memory;
export { WorldModel, Planner, compareObjects, locateObjects, chaseBall, ballInFlight, taskReward, relaxedSimd, wasmFile };
