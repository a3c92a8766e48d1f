#!/usr/bin/env bash
# Copies the weights of every cheetah-run model of the DMC tables (random and intermix: the
# paper's DPWM at the study's 400 × 64 and at 5 minutes, the CPU recipe, one-step, ADM_{K=3},
# ADM_{K=100}, MoSim) from runs/dmc/ to docs/results/weights/cheetah-run/<data>/<model>.safetensors,
# then checks each against its committed evaluation: `dpwm eval` on the same data and windows must
# give the numbers of docs/results/dmc/cheetah-run/<data>/<run>.json.
set -euo pipefail
cd "$(dirname "$0")/.."
dpwm=${DPWM:-target/release/dpwm}
declare -A name=([dpwm]=dpwm [dpwm_5min]=dpwm-5min [dpwm_recipe]=dpwm-recipe [one_step]=one-step
  [adm3]=adm-k3 [adm100]=adm-k100 [mosim]=mosim)
for data in random intermix; do
  out=docs/results/weights/cheetah-run/$data
  mkdir -p "$out"
  for run in dpwm dpwm_5min dpwm_recipe one_step adm3 adm100 mosim; do
    src=runs/dmc/cheetah-run/$data/$run/model.safetensors
    [ -f "$src" ] || { echo "missing $src: run scripts/repro-dmc.sh first" >&2; exit 1; }
    cp "$src" "$out/${name[$run]}.safetensors"
    check=$(mktemp -d)
    "$dpwm" eval --weights "$out/${name[$run]}.safetensors" --data "data/dmc/cheetah-run/$data" \
      --horizons 1,4,16,50,100,150,200 --windows 128 --out "$check" --name "$run" > /dev/null
    python3 - "$check/eval.json" "docs/results/dmc/cheetah-run/$data/$run.json" <<'PY'
import json, sys
got, want = (json.load(open(p)) for p in sys.argv[1:])
g = {s["k"]: s["mse_raw"] for s in got["scores"]}
for s in want["scores"]:
    if s["k"] in g and abs(g[s["k"]] - s["mse_raw"]) > 1e-6 * max(1.0, abs(s["mse_raw"])):
        sys.exit(f"{sys.argv[2]}: K = {s['k']}: eval gives {g[s['k']]}, the table {s['mse_raw']}")
print(f"{sys.argv[2]}: the committed weights reproduce it")
PY
    rm -r "$check"
  done
done
du -sh docs/results/weights
