#!/usr/bin/env bash
# The main DMC comparison with three training seeds (issue 39): DPWM (cpu recipe), the one-step
# MLP and ADM_{K=3} on the four random datasets and the two intermix ones, seeds 0, 1, 2 of
# `dpwm train --seed`, each run scored on the held-out evaluation episodes (eval.json) and on
# separate validation episodes (val/eval.json: the evaluation split of the same collection with
# seed 1, whose episode seeds no other split uses). Budget: each config's step count, the same
# for every seed (about 4.5 minutes of one core each; the measured seconds are in the JSON).
# Finished runs are skipped, so an interrupted study resumes; results are copied to
# docs/results/dmc/seeds/ as they finish. JOBS=2 runs two at a time; MODELS / DATASETS / SEEDS
# narrow it (the recipe's choice on validation: SEEDS=0 with the ablation's second-round configs,
# scripts/results-tables.py's dmc-recipe-val).
set -euo pipefail
cd "$(dirname "$0")/.."
make venv
cargo build --release -p dpwm-trainer --bin dpwm
# A copy, so that a rebuild while the study runs does not change its binary.
dpwm=target/seeds/dpwm
mkdir -p target/seeds && cp target/release/dpwm "$dpwm"
collect() { # out args...
  local out=$1; shift
  if [ -f "$out/meta.json" ]; then return; fi
  (cd trainer && ../.venv/bin/python -m collect "$@" --out "../$out")
}
datasets=${DATASETS:-"cheetah-run/random hopper-hop/random walker-run/random humanoid-walk/random cheetah-run/intermix humanoid-walk/intermix"}
models=${MODELS:-"dpwm_recipe one_step adm3"}
for d in $datasets; do
  task=${d%/*} policy=${d#*/}
  case $d in
    */random) n=100 e=10 ;;
    cheetah-run/intermix) n=30 e=5 ;;
    humanoid-walk/intermix) n=10 e=2 ;; # the planner costs ~85 s per humanoid episode
  esac
  collect "data/dmc/$d" dmc --task "$task" --policy "$policy" --episodes "$n" --eval-episodes "$e" --seed 0
  collect "data/dmc/$d-val" dmc --task "$task" --policy "$policy" --episodes 1 --eval-episodes "$e" --seed 1
done

run() { # dataset model seed
  local d=$1 m=$2 s=$3 run="runs/seeds/$1/$2-seed$3" kept="docs/results/dmc/seeds/$1"
  if [ ! -f "$run/eval.json" ]; then
    mkdir -p "$run"
    RAYON_NUM_THREADS=1 "$dpwm" train --config "trainer/configs/dmc/$d/$m.toml" --seed "$s" --out "$run" --resume \
      > "$run.log" 2>&1 || { echo "FAILED $run: see $run.log"; return 1; }
  fi
  if [ ! -f "$run/val/eval.json" ]; then
    RAYON_NUM_THREADS=1 "$dpwm" eval --weights "$run/model.safetensors" --data "data/dmc/$d-val" \
      --horizons 1,16,100,200 --windows 128 --out "$run/val" --name "$m-seed$s" > /dev/null
  fi
  mkdir -p "$kept"
  cp "$run/eval.json" "$kept/$m-seed$s.json"
  cp "$run/val/eval.json" "$kept/$m-seed$s.val.json"
  echo "done $run ($(grep -o 'trained in [0-9]* s' "$run.log" || true))"
}
export -f run; export dpwm
for d in $datasets; do for m in $models; do for s in ${SEEDS:-0 1 2}; do echo "$d $m $s"; done; done; done \
  | xargs -P "${JOBS:-1}" -L 1 bash -c 'run "$@"' _
