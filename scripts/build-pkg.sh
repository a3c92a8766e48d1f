#!/usr/bin/env bash
# Builds the npm package `dpwm` into pkg/: wasm-pack (release, simd128, ES module for browsers
# and Node), wasm-opt (the name section stripped), then names the package and adds its `exports`,
# and words wasm-bindgen's runtime errors. Run it as `make pkg`, which sets the
# wasm target's flags (simd128 and the path remapping that makes the bytes reproducible).
set -euo pipefail
cd "$(dirname "$0")/.."
[ -n "${CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUSTFLAGS:-}" ] || { echo "build-pkg.sh: run it as make pkg" >&2; exit 1; }
wasm-pack build crates/dpwm-wasm --release --target web --out-dir ../../pkg --out-name dpwm
# The same crate with relaxed SIMD as well (feature relaxed-simd: fast numerics' products as
# multiply-adds; only the two workspace crates rebuild); init() loads it where the engine
# validates it. Its JS glue must be the one above, byte for byte.
wasm-pack build crates/dpwm-wasm --release --target web --out-dir ../../target/pkg-relaxed --out-name dpwm \
  -- --features relaxed-simd
cmp pkg/dpwm.js target/pkg-relaxed/dpwm.js || { echo "build-pkg.sh: the relaxed-SIMD build's glue differs" >&2; exit 1; }
# The name section (function names for stack traces: 8 % of the module, 9 % gzipped) stripped by
# binaryen's wasm-opt from npm, pinned in scripts/wasm-opt (Debian's wasm-opt 108 breaks the
# module). No optimization passes: measured, -O2/-O3 make the gzipped module larger and no faster,
# and so does LTO (docs/benchmarks.md).
strip() { # in out
  scripts/wasm-opt/node_modules/.bin/wasm-opt --strip-debug --strip-producers --enable-simd \
    --enable-relaxed-simd --enable-reference-types --enable-bulk-memory --enable-nontrapping-float-to-int \
    --enable-sign-ext --enable-mutable-globals --enable-multivalue "$1" -o "$2.tmp"
  mv "$2.tmp" "$2"
}
strip pkg/dpwm_bg.wasm pkg/dpwm_bg.wasm
strip target/pkg-relaxed/dpwm_bg.wasm pkg/dpwm_relaxed_bg.wasm
node --input-type=module -e '
import { readFileSync, writeFileSync, renameSync } from "node:fs";
const path = "pkg/package.json";
const p = JSON.parse(readFileSync(path, "utf8"));
p.name = "dpwm";
p.exports = {
  ".": { types: "./dpwm.d.ts", default: "./dpwm.js" },
  "./dpwm_bg.wasm": "./dpwm_bg.wasm",
  "./dpwm_relaxed_bg.wasm": "./dpwm_relaxed_bg.wasm",
  "./package.json": "./package.json",
};
// import.meta.resolve, which the README example uses, is unflagged from Node 20.6.
p.engines = { node: ">=20.6" };
p.keywords = ["world-model", "dpwm", "webassembly", "model-predictive-control", "reinforcement-learning", "mujoco"];
// The licence texts wasm-pack copied beside the module ship in the tarball too.
p.files = [...new Set([...p.files, "dpwm_relaxed_bg.wasm", "LICENSE-MIT", "LICENSE-APACHE"])];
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
# `wasmFile()`: the relaxed-SIMD module where the engine validates it, which init() then fetches.
node scripts/pkg-wasm-file.mjs pkg/dpwm.js pkg/dpwm.d.ts
# Handles that cannot be forged: each object's pointer in a module-private WeakMap, not on the
# object (tests/node/handles.test.mjs).
node scripts/pkg-handles.mjs pkg/dpwm.js
# The raw exports' JS values (externrefs) are `unknown` to TypeScript, not `any`: no `any` is
# left in dpwm.d.ts (tests/node/types.test.mjs).
node --input-type=module -e '
import { readFileSync, writeFileSync, renameSync } from "node:fs";
const path = "pkg/dpwm.d.ts";
const ts = readFileSync(path, "utf8").replace(/\b(\w+): any\b/g, "$1: unknown").replace(/=> any\b/g, "=> unknown");
writeFileSync(path + ".tmp", ts);
renameSync(path + ".tmp", path);
'
# wasm-pack's pkg/.gitignore ignores everything: pkg/ is committed.
rm -f pkg/.gitignore
ls -l pkg/dpwm_bg.wasm pkg/dpwm_relaxed_bg.wasm
