#!/usr/bin/env bash
# Every Pong model the demo has shipped (www/assets/pong.safetensors at each commit that changed
# it), scored again with today's `dpwm eval` on the same 256 held-out windows per K, into
# docs/results/pong/shipped/<commit>.json (docs/results.md, table pong-shipped). Collects
# data/pong first where it is missing; a model already scored is skipped.
set -euo pipefail
cd "$(dirname "$0")/.."
make venv
cargo build --release -q -p dpwm-trainer --bin dpwm
if [ ! -f data/pong/meta.json ]; then
  (cd trainer && ../.venv/bin/python -m collect pong --episodes 20 --eval-episodes 4 --max-steps 2000 --seed 0 --out ../data/pong)
fi
out=docs/results/pong/shipped
mkdir -p "$out" runs/pong-shipped
for commit in $(git -c core.abbrev=7 log --format=%h --reverse -- www/assets/pong.safetensors); do
  [ -f "$out/$commit.json" ] && continue
  weights=runs/pong-shipped/$commit.safetensors
  git show "$commit:www/assets/pong.safetensors" > "$weights.tmp" && mv "$weights.tmp" "$weights"
  RAYON_NUM_THREADS=${RAYON_NUM_THREADS:-1} target/release/dpwm eval --weights "$weights" --data data/pong \
    --horizons 1,2,4,16,100,200,400 --windows 256 --out "runs/pong-shipped/$commit" --name "$commit" > /dev/null
  cp "runs/pong-shipped/$commit/eval.json" "$out/$commit.json.tmp" && mv "$out/$commit.json.tmp" "$out/$commit.json"
  echo "scored $commit"
done
