#!/usr/bin/env bash
# Play's re-anchoring rules for the Pong model the page ships (77d989c; docs/results.md, "Play
# that stays Pong"): candidates on the validation starts with the chasing player (where the
# page's rule is chosen), then the rule before and the chosen one with every script on the
# held-out starts; and the sixth round's models (runs/pong-dpwm-NAME/, trained by their configs)
# with both rules, and on 32 validation starts with the page's. 16 starts unless a line says.
# Each run is skipped when its JSON exists (with the shares over every step, the ball moving as
# Pong's among them); two at a time, one thread each.
#
#   bash scripts/pong-play-rules.sh
set -euo pipefail
cd "$(dirname "$0")/.."
DPWM=${DPWM:-target/release/dpwm}
[ -x "$DPWM" ] || cargo build --release -q --bin dpwm
export RAYON_NUM_THREADS=1
# The model the rules were chosen for: the page's from 77d989c to the sixth round.
W=runs/pong-shipped/77d989c.safetensors
if [ ! -f "$W" ]; then
  mkdir -p runs/pong-shipped && git show 77d989c:www/assets/pong.safetensors > "$W.tmp" && mv "$W.tmp" "$W"
fi
OUT=docs/results/pong/play
mkdir -p "$OUT/rules" "$OUT/starts32"

# name weights data script [dpwm play flags]
runs() {
  # Candidates (validation starts, chase): how often, how early, how the ball is drawn.
  for r in "64 0 0" "64 0 0.2" "64 0 0.3" "64 0 0.5" "32 0 0.3" "16 0 0.3" \
    "64 8 0.3" "64 12 0.3" "64 16 0.3" "64 24 0.3" "64 16 0" "64 16 0.4" "64 16 0.15"; do
    set -- $r
    echo "rules/every$1-early$2-sharp$3.val $W data/pong-val chase --every $1 --early $2 --ball-sharp $3"
  done
  # The chosen rule re-anchored on its frames snapped to Pong's colours (objects over 0.1 … 0.5).
  for a in 0.1 0.25 0.5; do
    echo "rules/every64-early16-sharp0.3-snap$a.val $W data/pong-val chase --early 16 --ball-sharp 0.3 --snap $a"
  done
  # The rule before (every 64) and the chosen one, every script, held-out and validation starts.
  for s in recorded up-down up chase; do
    echo "bounce-$s $W data/pong $s"
    echo "bounce-$s-early16 $W data/pong $s --early 16 --ball-sharp 0.3"
  done
  for s in up-down chase; do
    echo "bounce-$s.val $W data/pong-val $s"
    echo "bounce-$s-early16.val $W data/pong-val $s --early 16 --ball-sharp 0.3"
  done
  # The sixth round (issue 42): the serving line and its control, then the mirrored serve and
  # its control, validation starts.
  for m in serve bounce-more serve-mirror serve-more; do
    for s in up-down chase; do
      echo "$m-$s.val runs/pong-dpwm-$m/model.safetensors data/pong-val $s"
      echo "$m-$s-early16.val runs/pong-dpwm-$m/model.safetensors data/pong-val $s --early 16 --ball-sharp 0.3"
    done
  done
  # 32 validation starts, the page's rule: the model shipped, the serving line, the mirror.
  for m in "shipped $W" "serve runs/pong-dpwm-serve/model.safetensors" \
    "serve-mirror runs/pong-dpwm-serve-mirror/model.safetensors"; do
    set -- $m
    for s in up-down chase; do
      echo "starts32/$1-$s-early16.val $2 data/pong-val $s --starts 32 --early 16 --ball-sharp 0.3"
    done
  done
  # The mirror, every script on the held-out starts.
  for s in recorded up-down up chase; do
    echo "serve-mirror-$s runs/pong-dpwm-serve-mirror/model.safetensors data/pong $s"
    echo "serve-mirror-$s-early16 runs/pong-dpwm-serve-mirror/model.safetensors data/pong $s --early 16 --ball-sharp 0.3"
  done
}
one() { # name weights data script flags...
  local name=$1 weights=$2 data=$3 script=$4
  shift 4
  [ -f "$OUT/$name.json" ] && grep -q ball_as_pong "$OUT/$name.json" && return 0
  case " $* " in *" --starts "*) ;; *) set -- --starts 16 "$@" ;; esac
  "$DPWM" play --weights "$weights" --data "$data" --script "$script" --out "$OUT/$name.json" "$@" |
    tail -1 | sed "s#^#$name: #"
}
export -f one
export DPWM OUT
runs | xargs -P 2 -L 1 bash -c 'one "$@"' _
