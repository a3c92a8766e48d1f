#!/usr/bin/env bash
# Builds the npm package `dpwm` into pkg/: wasm-pack (release, simd128, ES module for browsers
# and Node), then names the package and adds its `exports`. Run it as `make pkg`, which sets the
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
writeFileSync(path + ".tmp", JSON.stringify(p, null, 2) + "\n");
renameSync(path + ".tmp", path);
'
# wasm-pack's pkg/.gitignore ignores everything: pkg/ is committed.
rm -f pkg/.gitignore
ls -l pkg/dpwm_bg.wasm
