#!/usr/bin/env bash
# Builds the npm package `dpwm` into pkg/: wasm-pack (release, simd128, ES module for browsers
# and Node), then names the package and adds its `exports`, and words wasm-bindgen's runtime
# errors. Run it as `make pkg`, which sets the
# wasm target's flags (simd128 and the path remapping that makes the bytes reproducible).
set -euo pipefail
cd "$(dirname "$0")/.."
[ -n "${CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUSTFLAGS:-}" ] || { echo "build-pkg.sh: run it as make pkg" >&2; exit 1; }
wasm-pack build crates/dpwm-wasm --release --target web --out-dir ../../pkg --out-name dpwm
node --input-type=module -e '
import { readFileSync, writeFileSync, renameSync } from "node:fs";
const path = "pkg/package.json";
const p = JSON.parse(readFileSync(path, "utf8"));
p.name = "dpwm";
p.exports = {
  ".": { types: "./dpwm.d.ts", default: "./dpwm.js" },
  "./dpwm_bg.wasm": "./dpwm_bg.wasm",
  "./package.json": "./package.json",
};
p.engines = { node: ">=20" };
// The licence texts wasm-pack copied beside the module ship in the tarball too.
p.files = [...new Set([...p.files, "LICENSE-MIT", "LICENSE-APACHE"])];
writeFileSync(path + ".tmp", JSON.stringify(p, null, 2) + "\n");
renameSync(path + ".tmp", path);
'
# wasm-bindgen's runtime errors (a freed object used, a call into an object mid-call) in words
# that say what happened; tests/node/errors.test.mjs checks them.
node --input-type=module -e '
import { readFileSync, writeFileSync, renameSync } from "node:fs";
const path = "pkg/dpwm.js";
const js = readFileSync(path, "utf8");
const from = "throw new Error(getStringFromWasm0(arg0, arg1));";
if (js.split(from).length !== 2) throw new Error(`build-pkg.sh: ${from} not found once in ${path}`);
const messages = `
const RUNTIME_MESSAGES = {
    "null pointer passed to rust": "this object was freed (free() was called on it): it cannot be used any more",
    "recursive use of an object detected which would lead to unsafe aliasing in rust": "this object is in use by a call that has not returned",
    "attempted to take ownership of Rust value while it was borrowed": "this object is in use by a call that has not returned: free() it afterwards",
};
`;
const out = js.replace(from, "const m = getStringFromWasm0(arg0, arg1); throw new Error(RUNTIME_MESSAGES[m] ?? m);") + messages;
writeFileSync(path + ".tmp", out);
renameSync(path + ".tmp", path);
'
# wasm-pack's pkg/.gitignore ignores everything: pkg/ is committed.
rm -f pkg/.gitignore
ls -l pkg/dpwm_bg.wasm
