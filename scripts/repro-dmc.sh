#!/usr/bin/env bash
# The DeepMind Control reproduction of docs/results.md (paper Tab. 1, Tab. 2, Fig. 3) at CPU
# scale: collects the datasets it needs, trains and evaluates every config under
# trainer/configs/dmc/ (two runs at a time, one thread each), evaluates the K_max study on
# random-action data, and writes the tables and plots. Finished runs (an eval.json) are skipped,
# so an interrupted study resumes where it stopped. JOBS=1 runs one at a time.
set -euo pipefail
cd "$(dirname "$0")/.."
make venv
cargo build --release -p dpwm-trainer --bin dpwm
dpwm=target/release/dpwm
collect() { # out args...
  local out=$1; shift
  if [ -f "$out/meta.json" ]; then return; fi
  (cd trainer && ../.venv/bin/python -m collect "$@" --out "../$out")
}
for task in cheetah-run humanoid-walk hopper-hop walker-run; do
  collect "data/dmc/$task/random" dmc --task "$task" --policy random --episodes 100 --eval-episodes 10 --seed 0
done
collect data/dmc/cheetah-run/intermix dmc --task cheetah-run --policy intermix --episodes 30 --eval-episodes 5 --seed 0
# The planner costs ~85 s per humanoid episode: 10 + 2 episodes (~17 min of one core).
collect data/dmc/humanoid-walk/intermix dmc --task humanoid-walk --policy intermix --episodes 10 --eval-episodes 2 --seed 0

train() { # config
  local run="runs/${1#trainer/configs/}"; run="${run%.toml}"
  if [ -f "$run/eval.json" ]; then echo "have $run"; return; fi
  RAYON_NUM_THREADS=1 "$dpwm" train --config "$1" --out "$run" --resume > "$run.log" 2>&1 \
    && echo "done $run ($(grep -o 'trained in [0-9]* s' "$run.log" || true))" \
    || { echo "FAILED $run: see $run.log"; return 1; }
}
export -f train; export dpwm
mkdir -p runs/dmc
# Tab. 1's models on the four random datasets first, the costly K_max = 400 run last.
order() {
  for m in dpwm dpwm_recipe adm3 mosim one_step adm100 dpwm_5min; do ls trainer/configs/dmc/*/random/$m.toml; done
  for m in dpwm dpwm_recipe adm3 mosim adm100 one_step dpwm_5min dpwm_k50 dpwm_k400; do echo trainer/configs/dmc/cheetah-run/intermix/$m.toml; done
  ls trainer/configs/dmc/cheetah-run/random/*_20min.toml # the 4× budget check
  ls trainer/configs/dmc/humanoid-walk/intermix/*.toml
}
order | xargs -P "${JOBS:-2}" -I{} bash -c 'mkdir -p "$(dirname runs/${1#trainer/configs/})" && train "$1"' _ {}

# The K_max study out of distribution: trained on intermix, evaluated on random actions.
dense=1,2,4,8,16,25,35,50,70,100,125,150,175,200
for m in dpwm_k50 dpwm dpwm_k400; do
  out=runs/dmc/cheetah-run/intermix-on-random/$m
  [ -f "$out/eval.json" ] || RAYON_NUM_THREADS=1 "$dpwm" eval --weights "runs/dmc/cheetah-run/intermix/$m/model.safetensors" \
    --data data/dmc/cheetah-run/random --horizons "$dense" --windows 128 --out "$out" --name "$m" > /dev/null
done
.venv/bin/python scripts/dmc-results.py
