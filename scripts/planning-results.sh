#!/usr/bin/env bash
# docs/planning.md's results: the references and the planning models on unseen seeds (777), then
# the table and plot of docs/results/planning/ from them and from the model-based RL rounds of
# scripts/mbrl.sh (runs/mbrl/…). Each run is skipped when its plan.json is complete.
#
#   bash scripts/planning-results.sh            # after `bash scripts/mbrl.sh` (and KIND=one_step, adm3)
set -euo pipefail
cd "$(dirname "$0")/.."
DPWM=${DPWM:-target/release/dpwm}
[ -x "$DPWM" ] || cargo build --release -q --bin dpwm
export RAYON_NUM_THREADS=${RAYON_NUM_THREADS:-1}
SEED=777 EPISODES=5 TASK=cheetah-run
OUT=runs/plan/$TASK
W=docs/results/weights/$TASK
mkdir -p "$OUT"

# References: uniform random actions, and the collectors' MPPI over the true simulator (horizon
# 12, 32 samples, dm_control's reward), on the same episode seeds SEED·10^6 + i.
for policy in random planner; do
  [ -f "$OUT/$policy/meta.json" ] ||
    "$DPWM" collect dmc --task "$TASK" --policy "$policy" --episodes "$EPISODES" --eval-episodes 1 \
      --seed "$SEED" --out "$OUT/$policy" > /dev/null
done

# The planning models (the last round of each model-based RL run) and the DMC study's models
# trained on the full random (100 k steps) and intermix datasets, at the planner's defaults.
plan() { # name weights [planner flags]
  "$DPWM" plan --weights "$2" --task "$TASK" --episodes "$EPISODES" --seed "$SEED" --out "$OUT/$1" "${@:3}" | tail -1
}
plan planning-dpwm "$W/planning/dpwm.safetensors"
plan planning-one-step "$W/planning/one-step.safetensors"
plan planning-adm-k3 "$W/planning/adm-k3.safetensors"
# At about DPWM's wall-clock per decision: the one-step model with 4× the plans (256 × 2).
plan planning-one-step-s256 "$W/planning/one-step.safetensors" --samples 256
plan random-dpwm-recipe "$W/random/dpwm-recipe.safetensors"
plan random-one-step "$W/random/one-step.safetensors"
plan intermix-dpwm-recipe "$W/intermix/dpwm-recipe.safetensors"

# The last round's models trained 4× a DPWM round longer on the same 100 k steps (7200 DPWM steps;
# the baselines the same wall-clock at the DMC study's ratios: one-step 96 000, ADM_{K=3} 24 000),
# warm-started from round 8 with its normalizer; their weights kept beside the others.
longer() { # kind weights-name steps
  local run=runs/plan-long/$1 r8=runs/mbrl/$TASK/$1-s0/r8
  if [ ! -f "$W/planning/$2-long.safetensors" ]; then
    mkdir -p "$run"
    sed -e "s/^name = .*/name = \"mbrl-$1-r8-long\"/" -e "s/^steps = .*/steps = $3/" -e 's/^seed = 8/seed = 9/' \
      -e "s/^checkpoint_every = .*/checkpoint_every = $(($3 / 8))/" -e "s#^init = .*#init = \"$r8/model/model.safetensors\"#" \
      "$r8/train.toml" > "$run/train.toml"
    "$DPWM" train --config "$run/train.toml" --out "$run/model" --resume > "$run/train.log" 2>&1
    cp "$run/model/model.safetensors" "$W/planning/$2-long.safetensors"
  fi
  plan "planning-$2-long" "$W/planning/$2-long.safetensors"
}
longer dpwm dpwm 7200
longer one_step one-step 96000
longer adm3 adm-k3 24000

ret() { python3 -c "import json,sys; r=[e['return'] for e in json.load(open(sys.argv[1]))['splits']['train']]; print(sum(r)/len(r))" "$1"; }
# The rounds' results kept in git: each run's random/meta.json and rR/plan*/plan.json.
KEPT=docs/results/planning/$TASK
runs=()
for kind in dpwm one_step adm3; do
  src=runs/mbrl/$TASK/$kind-s0
  [ -d "$src/r1" ] || continue
  (cd "$src" && find random/meta.json r*/plan*/plan.json r*/train.toml 2>/dev/null) | while read -r f; do
    mkdir -p "$KEPT/rounds/$kind/$(dirname "$f")"
    cp "$src/$f" "$KEPT/rounds/$kind/$f"
  done
  runs+=("$KEPT/rounds/$kind")
done
for name in planning-dpwm planning-one-step planning-adm-k3 planning-one-step-s256 random-dpwm-recipe random-one-step \
  intermix-dpwm-recipe planning-dpwm-long planning-one-step-long planning-adm-k3-long; do
  mkdir -p "$KEPT/eval/$name"
  cp "$OUT/$name/plan.json" "$KEPT/eval/$name/plan.json"
done
"$DPWM" plan-report --runs "${runs[@]}" \
  --eval "DPWM, last round's model (seeds 777)=$KEPT/eval/planning-dpwm" \
  "one-step, last round's model (seeds 777)=$KEPT/eval/planning-one-step" \
  "ADM (K up to 3), last round's model (seeds 777)=$KEPT/eval/planning-adm-k3" \
  "one-step with 256 plans (about DPWM's time per decision)=$KEPT/eval/planning-one-step-s256" \
  "DPWM recipe, full random data (100 k)=$KEPT/eval/random-dpwm-recipe" \
  "one-step, full random data (100 k)=$KEPT/eval/random-one-step" \
  "DPWM recipe, intermix data=$KEPT/eval/intermix-dpwm-recipe" \
  "DPWM, last round's model trained 4× a round longer (seeds 777)=$KEPT/eval/planning-dpwm-long" \
  "one-step, the same extra wall-clock (seeds 777)=$KEPT/eval/planning-one-step-long" \
  "ADM (K up to 3), the same extra wall-clock (seeds 777)=$KEPT/eval/planning-adm-k3-long" \
  --reference "random actions=$(ret "$OUT/random/meta.json")" "MPPI over the true simulator (H 12, 32 samples)=$(ret "$OUT/planner/meta.json")" \
  --out "$KEPT/report"
