#!/usr/bin/env bash
# Model-based RL rounds on a DMC task (docs/planning.md): a few random episodes, then rounds of
# plan → collect → retrain (warm start) with `dpwm plan` in the real simulator.
#
#   bash scripts/mbrl.sh                       # DPWM (cpu recipe) on cheetah-run, into runs/mbrl/
#   KIND=one_step bash scripts/mbrl.sh         # the same rounds over the one-step model (or adm3)
#
# Settings (environment): TASK, KIND (dpwm | one_step | adm3), SEED, RANDOM_EPISODES, ROUNDS,
# KMAX (DPWM's largest training horizon; default 16, about the planner's horizon),
# PER_ROUND (episodes planned per round), STEPS0 / STEPS (training steps of round 0 / later
# rounds, in DPWM's batches of 16; the baselines get the same wall-clock, as in the DMC study),
# PLAN_ARGS (planner flags of `dpwm plan`), JOBS (planners run at once, each on its own core;
# PER_ROUND a multiple of it) from round JOBS_FROM on (one before it), OUT. Environment steps used after round r:
# 1000 · (RANDOM_EPISODES + r · PER_ROUND).
#
# Resumable and kill-safe: a finished step is skipped (its output exists), training resumes at
# its checkpoint and planning at its last finished episode.
set -euo pipefail
cd "$(dirname "$0")/.."

TASK=${TASK:-cheetah-run}
KIND=${KIND:-dpwm}
SEED=${SEED:-0}
RANDOM_EPISODES=${RANDOM_EPISODES:-20}
ROUNDS=${ROUNDS:-8}
PER_ROUND=${PER_ROUND:-10}
STEPS0=${STEPS0:-1800}
STEPS=${STEPS:-900}
KMAX=${KMAX:-16}
JOBS=${JOBS:-1}
JOBS_FROM=${JOBS_FROM:-1}
(( PER_ROUND % JOBS == 0 )) || { echo "mbrl: PER_ROUND ($PER_ROUND) must be a multiple of JOBS ($JOBS)" >&2; exit 1; }
PLAN_ARGS=${PLAN_ARGS:-}
OUT=${OUT:-runs/mbrl/$TASK/$KIND-s$SEED}
DPWM=${DPWM:-target/release/dpwm}
# One thread per run: two runs share the 2 cores.
export RAYON_NUM_THREADS=${RAYON_NUM_THREADS:-1}

[ -x "$DPWM" ] || cargo build --release -q --bin dpwm
mkdir -p "$OUT"

# One run's training config: the kind's model and batch, `steps` scaled to the kind's speed
# (the DMC study's 5-minute budgets: DPWM 1800 × 16, one-step 24000 × 256, ADM_{K=3} 6000 × 256).
config() { # round data steps init
  local round=$1 data=$2 steps=$3 init=${4:-}
  local model batch extra
  case "$KIND" in
    dpwm) model='kind = "dpwm"
preset = "cpu-recipe"'
      batch=16 extra="k_max = $KMAX
horizon = \"mix\"
prefix_targets = 8" ;;
    one_step) model='kind = "one_step"
preset = "cpu-small"'
      batch=256 steps=$((steps * 40 / 3)) extra='k_max = 1' ;;
    adm3) model='kind = "adm"
preset = "cpu-small"'
      batch=256 steps=$((steps * 10 / 3)) extra='k_max = 3' ;;
    *) echo "mbrl: unknown KIND '$KIND' (dpwm, one_step, adm3)" >&2; exit 1 ;;
  esac
  cat <<TOML
name = "mbrl-$KIND-r$round"
data = "$data"

[model]
$model

[train]
steps = $steps
batch = $batch
lr = 1e-3
$extra
seed = $((SEED * 1000 + round))
checkpoint_every = $(( (steps + 3) / 4 ))
${init:+init = \"$init\"
init_normalizer = true}

[eval]
horizons = [1, 16, 50]
curve = [1, 4, 16, 30, 50]
windows = 64
TOML
}

train() { # round data steps init
  local dir=$OUT/r$1/model
  [ -f "$dir/eval.json" ] && return
  mkdir -p "$dir"
  config "$@" > "$OUT/r$1/train.toml"
  "$DPWM" train --config "$OUT/r$1/train.toml" --out "$dir" --resume > "$OUT/r$1/train.log" 2>&1
}

# Round 0: random episodes (seeds SEED·10^6 + i) and a model trained on them alone.
[ -f "$OUT/random/meta.json" ] ||
  "$DPWM" collect dmc --task "$TASK" --policy random --episodes "$RANDOM_EPISODES" --eval-episodes 4 \
    --seed "$SEED" --out "$OUT/random" > /dev/null
train 0 "$OUT/random" "$STEPS0"
# Absolute: the collectors run in their own directory.
sources=("$(realpath "$OUT/random")")
for r in $(seq 1 "$ROUNDS"); do
  prev=$OUT/r$((r - 1))/model/model.safetensors
  # The round's episodes over JOBS planners at once, job j into r$r/plan (j = 0) or r$r/plan-$j,
  # with seeds 1000 · (j + 1) + 100 · SEED + r: never the random data's, nor the reports' (777).
  dirs=() pids=()
  mkdir -p "$OUT/r$r"
  jobs=1
  (( r < JOBS_FROM )) || jobs=$JOBS
  for j in $(seq 0 $((jobs - 1))); do
    dir=$OUT/r$r/plan
    [ "$j" = 0 ] || dir=$OUT/r$r/plan-$j
    # shellcheck disable=SC2086
    "$DPWM" plan --weights "$prev" --task "$TASK" --episodes $((PER_ROUND / jobs)) \
      --seed $((1000 * (j + 1) + 100 * SEED + r)) --out "$dir" $PLAN_ARGS > "$dir.log" 2>&1 &
    dirs+=("$dir") pids+=($!)
  done
  for pid in "${pids[@]}"; do wait "$pid"; done # set -e: a failed planner stops the rounds
  for dir in "${dirs[@]}"; do
    tail -1 "$dir.log"
    sources+=("$(realpath "$dir")")
  done
  [ -f "$OUT/r$r/data/meta.json" ] || "$DPWM" collect merge "${sources[@]}" --out "$OUT/r$r/data" > /dev/null
  train "$r" "$OUT/r$r/data" "$STEPS" "$prev"
  echo "round $r: $((1000 * (RANDOM_EPISODES + r * PER_ROUND))) environment steps; $(tail -1 "$OUT/r$r/train.log")"
done
