"""The physics check of MuJoCo's WebAssembly build against dm_control (docs/planning.md): one
cheetah-run episode of dm_control from a known state, with 1000 seeded uniform actions, written
as tests/golden/cheetah-physics.json for tests/node/mujoco.test.mjs to replay.

    .venv/bin/python scripts/cheetah-physics.py [--seed 777] [--out tests/golden/cheetah-physics.json]

The start is dm_control's own reset state rounded to float32 (as the datasets store states), set
through `physics.reset_context()`; the steps are `env.step`, the datasets' path.
"""

import argparse
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "trainer"))
from collect import dmc  # noqa: E402

STEPS_KEPT = [1, 2, 10, 100, 300, 1000]


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--seed", type=int, default=777)
    p.add_argument("--out", default="tests/golden/cheetah-physics.json")
    args = p.parse_args()
    env = dmc.load("cheetah-run", args.seed)
    env.reset()
    physics = env.physics
    start = physics.get_state().astype(np.float32).astype(np.float64)
    with physics.reset_context():
        physics.set_state(start)
    actions = np.random.default_rng(args.seed).uniform(-1, 1, size=(1000, physics.model.nu))
    states, rewards = {}, []
    for t, a in enumerate(actions, start=1):
        step = env.step(a)
        rewards.append(float(step.reward))
        if t in STEPS_KEPT:
            states[str(t)] = physics.get_state().tolist()
    out = {
        "task": "cheetah-run",
        "seed": args.seed,
        "nq": int(physics.model.nq),
        "nv": int(physics.model.nv),
        "timestep": float(physics.model.opt.timestep),
        "start": start.tolist(),
        "actions": actions.tolist(),
        "states": states,
        "return": float(sum(rewards)),
    }
    with open(args.out + ".tmp", "w") as f:
        json.dump(out, f)
    os.replace(args.out + ".tmp", args.out)
    print(f"wrote {args.out}: return {out['return']:.3f}, state at step 1000 {states['1000'][:3]}")


if __name__ == "__main__":
    main()
