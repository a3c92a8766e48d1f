#!/usr/bin/env bash
# Collects the full-size datasets used for training (kept out of git, under data/):
# 100 training + 10 evaluation episodes per DMC task for the random and ou policies, intermix
# for cheetah-run and humanoid-walk, and 20 + 4 Pong episodes. Safe to re-run: finished
# datasets (with a meta.json) are skipped.
set -euo pipefail
cd "$(dirname "$0")/.."
make venv
py=.venv/bin/python
collect() { # out args...
  local out=$1; shift
  if [ -f "$out/meta.json" ]; then echo "have $out"; return; fi
  (cd trainer && "../$py" -m collect "$@" --out "../$out")
}
for task in cheetah-run humanoid-walk hopper-hop walker-run; do
  for policy in random ou; do
    collect "data/dmc/$task/$policy" dmc --task "$task" --policy "$policy" --episodes 100 --eval-episodes 10 --seed 0
  done
done
collect data/pong pong --episodes 20 --eval-episodes 4 --max-steps 2000 --seed 0
for task in cheetah-run humanoid-walk; do
  collect "data/dmc/$task/intermix" dmc --task "$task" --policy intermix --episodes "${INTERMIX_EPISODES:-100}" --eval-episodes 10 --seed 0
done
