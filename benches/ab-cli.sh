#!/usr/bin/env bash
# Two builds of the `dpwm` binary side by side, rounds interleaved (docs/benchmarks.md): wall time
# of a short training run of the cheetah-run recipe (80 steps), of the two-frame skip Pong model
# (12 steps, from scratch) and of `dpwm eval` of the committed recipe model, one thread each.
#   bash benches/ab-cli.sh BEFORE_BINARY AFTER_BINARY [ROUNDS]
# Needs data/dmc/cheetah-run/random (scripts/collect-all.sh) and collects a small Pong set itself.
set -euo pipefail
cd "$(dirname "$0")/.."
before=$1 after=$2 rounds=${3:-5}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
(cd trainer && ../.venv/bin/python -m collect pong --episodes 2 --eval-episodes 1 --max-steps 300 --seed 0 \
  --out "$tmp/pong" > /dev/null 2>&1)
sed -e 's/^steps = .*/steps = 80/' trainer/configs/dmc/cheetah-run/random/dpwm_recipe.toml > "$tmp/state.toml"
sed -e 's/^steps = .*/steps = 12/' -e 's/^warmup = .*/warmup = 1/' -e '/^init = /d' -e 's/^k_max = .*/k_max = 40/' \
  -e "s#^data = .*#data = \"$tmp/pong\"#" -e 's/^windows = .*/windows = 4/' -e 's/^batch = .*/batch = 4/' \
  -e 's/^horizons = .*/horizons = [1, 16]/' -e 's/^curve = .*/curve = [1, 16]/' \
  trainer/configs/pong/dpwm-skip-log.toml > "$tmp/pong.toml"
seconds() { # command...
  local s e
  s=$(date +%s.%N)
  RAYON_NUM_THREADS=1 "$@" > /dev/null 2>&1
  e=$(date +%s.%N)
  python3 -c "print(f'{$e - $s:.3f}')"
}
echo "| round | build | train state s | train Pong s | eval s |"
echo "|---:|---|---:|---:|---:|"
for r in $(seq "$rounds"); do
  for b in before after; do
    bin=$before; [ "$b" = after ] && bin=$after
    rm -rf "$tmp/run"
    t1=$(seconds "$bin" train --config "$tmp/state.toml" --out "$tmp/run/state")
    t2=$(seconds "$bin" train --config "$tmp/pong.toml" --out "$tmp/run/pong")
    t3=$(seconds "$bin" eval --weights docs/results/weights/cheetah-run/random/dpwm-recipe.safetensors \
      --data data/dmc/cheetah-run/random --horizons 1,16,100,200 --windows 128 --out "$tmp/run/eval")
    echo "| $r | $b | $t1 | $t2 | $t3 |"
  done
done
