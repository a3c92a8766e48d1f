"""`python -m collect serve`: one long-lived dm_control environment stepped over JSON lines, for
`dpwm plan` (a planner in Rust choosing every action). Each request is one line on stdin, each
answer one line on stdout:

    {"cmd": "reset", "seed": S}              -> {"state": [...]}
    {"cmd": "step", "action": [...]}         -> {"state": [...], "reward": r, "done": false}
    {"cmd": "save", "file": "train/ep_00000.npz"}
        -> {"file": ..., "seed": S, "steps": T, "sha256": ..., "return": R}  (the episode so far)
    {"cmd": "meta", "policy": ..., "policy_params": {...}, "seed": S, "splits": {...}}
        -> {"ok": true}  (meta.json, atomically, in the layout of docs/data-format.md)

An error is answered {"error": "..."} and the server goes on.
"""

import json
import os
import sys

import numpy as np

from . import common, dmc


class Server:
    def __init__(self, task, out):
        self.task, self.out, self.env = task, out, None

    def reset(self, seed):
        self.env, self.seed = dmc.load(self.task, seed), seed
        self.env.reset()
        self.obs, self.actions, self.rewards = [dmc.state(self.env.physics)], [], []
        return {"state": self.obs[0].tolist()}

    def step(self, action):
        if self.env is None:
            raise ValueError("step before reset")
        spec = self.env.action_spec()
        a = np.asarray(action, dtype=np.float64)
        if a.shape != spec.shape or not np.isfinite(a).all():
            raise ValueError(f"action of shape {a.shape} (finite values of shape {spec.shape} expected)")
        ts = self.env.step(np.clip(a, spec.minimum, spec.maximum))
        self.obs.append(dmc.state(self.env.physics))
        self.actions.append(a.astype(np.float32))
        self.rewards.append(ts.reward or 0.0)
        return {"state": self.obs[-1].tolist(), "reward": float(self.rewards[-1]), "done": bool(ts.last())}

    def save(self, file):
        if not self.actions:
            raise ValueError("no steps to save")
        path = os.path.join(self.out, file)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        rewards = np.asarray(self.rewards, dtype=np.float32)
        sha = common.save_episode(path, obs=np.stack(self.obs), actions=np.stack(self.actions),
                                  rewards=rewards, seed=np.int64(self.seed))
        return {"file": file, "seed": self.seed, "steps": len(self.actions), "sha256": sha,
                "return": round(float(rewards.sum()), 3)}

    def meta(self, policy, policy_params, seed, splits):
        common.write_meta(self.out, {**dmc.meta(self.task, policy, policy_params, seed), "splits": splits})
        return {"ok": True}


def serve(task, out):
    server = Server(task, out)
    for line in sys.stdin:
        try:
            req = json.loads(line)
            cmd = req.pop("cmd")
            if cmd not in ("reset", "step", "save", "meta"):
                raise ValueError(f"unknown command {cmd!r}")
            answer = getattr(server, cmd)(**req)
        except Exception as e:  # the caller reports it; the environment lives on
            answer = {"error": f"{type(e).__name__}: {e}"}
        sys.stdout.write(json.dumps(answer) + "\n")
        sys.stdout.flush()


def merge(out, sources):
    """A dataset of every source's training episodes (copied) and the first source's evaluation
    episodes: what a round of model-based RL trains on."""
    import shutil

    metas = []
    for src in sources:
        with open(os.path.join(src, "meta.json")) as f:
            metas.append(json.load(f))
    envs = {m["env"] for m in metas}
    if len(envs) != 1:
        raise ValueError(f"the sources are of different tasks: {sorted(envs)}")
    splits = {"train": [], "eval": []}
    for i, (src, m) in enumerate(zip(sources, metas)):
        for split in ("train", "eval") if i == 0 else ("train",):
            for e in m["splits"][split]:
                file = f"{split}/s{i:03d}_{os.path.basename(e['file'])}"
                os.makedirs(os.path.join(out, split), exist_ok=True)
                shutil.copyfile(os.path.join(src, e["file"]), os.path.join(out, file))
                splits[split].append({**e, "file": file})
    meta = {**metas[0], "policy": "merged", "policy_params": {"sources": [
        {"dir": s, "policy": m["policy"], "episodes": len(m["splits"]["train"])} for s, m in zip(sources, metas)]},
        "splits": splits}
    meta.pop("collection", None)
    common.write_meta(out, meta)
    steps = sum(e["steps"] for e in splits["train"])
    print(f"merged {len(splits['train'])} training episodes ({steps} steps) from {len(sources)} datasets into {out}")
