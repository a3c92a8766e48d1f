// Loads the package exactly as a Node user does (README): the module's bytes from disk.
import { readFile } from "node:fs/promises";
import init, { WorldModel, Planner, compareObjects, taskReward } from "dpwm";

const wasm = await init({ module_or_path: await readFile(new URL(import.meta.resolve("dpwm/dpwm_bg.wasm"))) });
/** The module's linear memory (its size shows what calls keep). */
export const memory = wasm.memory;
export { WorldModel, Planner, compareObjects, taskReward };
