#!/usr/bin/env bash
# Issue 42's third and fourth rounds (docs/results.md, "The ball's course"): scores ball_track
# candidates (trainer/configs/pong/dpwm-NAME.toml, trained into runs/pong-dpwm-NAME/) on the
# validation episodes (data/pong-val) and the held-out ones (data/pong), 256 windows per K, into
# docs/results/pong/ball/, and regenerates the tables. `bash scripts/pong-track.sh [NAME...]`
# (the third round's track-w1 track-w4 by default; the fourth's: bounce-w1 track-w1-more).
set -euo pipefail
cd "$(dirname "$0")/.."
bin=target/release/dpwm
export RAYON_NUM_THREADS=1
if [ ! -f data/pong-val/meta.json ]; then
  $bin collect pong --episodes 1 --eval-episodes 4 --max-steps 2000 --seed 1 --out data/pong-val
fi
score() {  # NAME DATA SUFFIX
  local out=runs/pong-track-eval/$1$3 json=docs/results/pong/ball/$1$3.json
  $bin eval --weights "runs/pong-dpwm-$1/model.safetensors" --data "$2" --horizons 1,2,4,16,100,200,400 \
    --windows 256 --out "$out" --name "$1" > /dev/null
  cp "$out/eval.json" "$json.tmp" && mv "$json.tmp" "$json"
}
names=("$@")
[ $# -gt 0 ] || names=(track-w1 track-w4)
for m in "${names[@]}"; do
  score $m data/pong-val .val & score $m data/pong "" & wait
done
.venv/bin/python scripts/results-tables.py
