#!/usr/bin/env bash
# The CPU-scale DPWM ablation of docs/results.md: each option alone on cheetah-run and
# hopper-hop random at the study's config (400 × 64); a second round (the last token, the causal
# window, several horizons per window) at the recipe's ~5 min; the CPU recipe, the first recipe
# and the paper's DPWM at the same ~5 min on all four random datasets; ~20 min on cheetah-run. Two runs
# at a time, one thread each; finished runs (an eval.json) are skipped, so it resumes. Collects
# the datasets it needs. DPWM=path picks another build of the binary.
set -euo pipefail
cd "$(dirname "$0")/.."
make venv
for task in cheetah-run hopper-hop walker-run humanoid-walk; do
  [ -f "data/dmc/$task/random/meta.json" ] || (cd trainer && ../.venv/bin/python -m collect dmc \
    --task "$task" --policy random --episodes 100 --eval-episodes 10 --seed 0 --out "../data/dmc/$task/random")
done
[ -n "${DPWM:-}" ] || { cargo build --release -p dpwm-trainer --bin dpwm; DPWM=target/release/dpwm; }
export DPWM
train() { # config
  local run="runs/${1#trainer/configs/}"; run="${run%.toml}"
  [ -f "$run/eval.json" ] && return
  mkdir -p "$(dirname "$run")"
  RAYON_NUM_THREADS=1 "$DPWM" train --config "$1" --out "$run" --resume > "$run.log" 2>&1 \
    && echo "done $run ($(grep -o 'trained in [0-9]* s' "$run.log" || true))" \
    || { echo "FAILED $run: see $run.log"; return 1; }
}
export -f train
{
  for task in cheetah-run hopper-hop walker-run humanoid-walk; do
    echo "trainer/configs/dmc/$task/random/dpwm_recipe.toml"
    echo "trainer/configs/dmc/$task/random/dpwm_5min.toml"
  done
  # The second round (the last token, the causal window, several horizons per window).
  for task in cheetah-run hopper-hop; do
    for m in dpwm_last dpwm_recipe_last dpwm_recipe_last_mix dpwm_recipe_last_b8 dpwm_causal \
      dpwm_prefix8 dpwm_prefix8_b8 dpwm_prefix32; do
      echo "trainer/configs/dmc/$task/random/$m.toml"
    done
  done
  for m in dpwm_residual dpwm_gate dpwm_hcode dpwm_nodrop dpwm_mix dpwm_warmup dpwm_b16 dpwm_combo1; do
    echo "trainer/configs/dmc/hopper-hop/random/$m.toml"
  done
  # The first recipe (before the last token and the causal window).
  for task in cheetah-run hopper-hop walker-run humanoid-walk; do
    echo "trainer/configs/dmc/$task/random/dpwm_recipe1.toml"
  done
  echo trainer/configs/dmc/cheetah-run/random/dpwm_recipe1_20min.toml
  for task in cheetah-run hopper-hop; do
    echo "trainer/configs/dmc/$task/random/dpwm_recipe_20min.toml"
    echo "trainer/configs/dmc/$task/random/dpwm_paper_20min.toml"
  done
  # The first round on cheetah-run (skipped when done).
  for m in dpwm dpwm_b16 dpwm_residual dpwm_gate dpwm_hcode dpwm_nodrop dpwm_mix dpwm_warmup \
    dpwm_b16_nodrop dpwm_b16_gate dpwm_b16_gate_hcode dpwm_b16_gate_k200 dpwm_combo1; do
    echo "trainer/configs/dmc/cheetah-run/random/$m.toml"
  done
  echo trainer/configs/dmc/hopper-hop/random/dpwm.toml
} | xargs -P "${JOBS:-2}" -I{} bash -c 'train "$1"' _ {}
