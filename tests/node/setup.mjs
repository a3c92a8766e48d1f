// Loads the package exactly as a Node user does (README): the module's bytes from disk.
import { readFile } from "node:fs/promises";
import init, { WorldModel } from "dpwm";

await init({ module_or_path: await readFile(new URL(import.meta.resolve("dpwm/dpwm_bg.wasm"))) });
export { WorldModel };
