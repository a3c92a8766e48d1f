"""DeepMind Control episodes: physics state (qpos, qvel) per control step (action_repeat = 1)."""

import numpy as np

from . import common

TASKS = {
    "cheetah-run": ("cheetah", "run"),
    "humanoid-walk": ("humanoid", "walk"),
    "hopper-hop": ("hopper", "hop"),
    "walker-run": ("walker", "run"),
}

# Planner (MPPI over the true simulator) and intermix settings, recorded in meta.json.
PLANNER = {"horizon": 12, "samples": 32, "noise_std": 0.5, "temperature": 0.5, "momentum": 0.0}
INTERMIX = {"segment_start_prob": 0.01, "segment_len_min": 10, "segment_len_max": 20}
OU = {"theta": 0.15, "sigma": 0.3}


class _SettotalmassFilter:
    """Drops absl's one warning per loaded hopper that MuJoCo deprecates the `settotalmass`
    attribute of dm_control's model file: it says nothing about the data, once per episode."""

    @staticmethod
    def filter(record):
        return "settotalmass" not in record.getMessage()


def load(task, seed):
    import logging

    from dm_control import suite

    absl = logging.getLogger("absl")
    if not any(isinstance(f, _SettotalmassFilter) for f in absl.filters):
        absl.addFilter(_SettotalmassFilter())

    if task not in TASKS:
        raise SystemExit(f"unknown task '{task}' (known: {', '.join(TASKS)})")
    domain, name = TASKS[task]
    return suite.load(domain, name, task_kwargs={"random": seed})


def meta(task, policy, policy_params, seed):
    """A dataset's meta.json for `task` (docs/data-format.md), its splits still empty."""
    env = load(task, 0)
    nq, nv = int(env.physics.model.nq), int(env.physics.model.nv)
    return {
        "format_version": common.FORMAT_VERSION,
        "source": "dmc",
        "env": task,
        "policy": policy,
        "policy_params": policy_params,
        "seed": seed,
        "obs": {"dtype": "float32", "shape": [nq + nv], "layout": "qpos, qvel", "nq": nq, "nv": nv},
        "actions": {"type": "continuous", "dtype": "float32", "dim": int(env.action_spec().shape[0]), "low": -1.0, "high": 1.0},
        "control_timestep": float(env.control_timestep()),
        "action_repeat": 1,
        "versions": common.versions("numpy", "mujoco", "dm_control"),
        "splits": {},
    }


def state(physics):
    return np.concatenate([physics.data.qpos, physics.data.qvel]).astype(np.float32)


class Random:
    def __init__(self, env, rng):
        self.spec, self.rng = env.action_spec(), rng

    def __call__(self, env):
        return self.rng.uniform(self.spec.minimum, self.spec.maximum).astype(np.float64)


class OrnsteinUhlenbeck:
    """x ← x − θ x + σ ε, clipped to the action bounds: temporally correlated exploration."""

    def __init__(self, env, rng):
        self.spec, self.rng = env.action_spec(), rng
        self.x = np.zeros(self.spec.shape)

    def __call__(self, env):
        self.x = self.x - OU["theta"] * self.x + OU["sigma"] * self.rng.standard_normal(self.x.shape)
        return np.clip(self.x, self.spec.minimum, self.spec.maximum)


class Planner:
    """MPPI with the true simulator as its model and the task's own reward.

    Each control step: sample `samples` action sequences of length `horizon` around the shifted
    previous plan (Gaussian noise, `noise_std`), roll each out from the current physics state
    with dm_control's task hooks, weight them by exp((R − max R) / (temperature · std R)), and
    execute the first action of the weighted mean plan.
    """

    def __init__(self, env, rng):
        self.spec, self.rng = env.action_spec(), rng
        self.plan = np.zeros((PLANNER["horizon"],) + self.spec.shape)

    def _returns(self, env, sequences):
        physics, task = env.physics, env.task
        start = physics.get_state().copy()
        returns = np.zeros(len(sequences))
        for i, seq in enumerate(sequences):
            with physics.reset_context():
                physics.set_state(start)
            for a in seq:
                task.before_step(a, physics)
                physics.step(env._n_sub_steps)
                task.after_step(physics)
                returns[i] += task.get_reward(physics)
        with physics.reset_context():
            physics.set_state(start)
        return returns

    def __call__(self, env):
        lo, hi = self.spec.minimum, self.spec.maximum
        noise = self.rng.standard_normal((PLANNER["samples"],) + self.plan.shape) * PLANNER["noise_std"]
        sequences = np.clip(self.plan[None] + noise, lo, hi)
        sequences[0] = self.plan  # keep the current plan as a candidate
        returns = self._returns(env, sequences)
        scale = PLANNER["temperature"] * (returns.std() + 1e-6)
        w = np.exp((returns - returns.max()) / scale)
        self.plan = (w[:, None, None] * sequences).sum(0) / w.sum()
        action = self.plan[0].copy()
        self.plan = np.concatenate([self.plan[1:], self.plan[-1:]])
        return action


class Intermix:
    """The paper's intermix protocol: planner actions with short uniform-random segments."""

    def __init__(self, env, rng):
        self.planner, self.random, self.rng, self.left = Planner(env, rng), Random(env, rng), rng, 0

    def __call__(self, env):
        if self.left == 0 and self.rng.uniform() < INTERMIX["segment_start_prob"]:
            self.left = int(self.rng.integers(INTERMIX["segment_len_min"], INTERMIX["segment_len_max"] + 1))
        if self.left > 0:
            self.left -= 1
            return self.random(env)
        return self.planner(env)


POLICIES = {"random": Random, "ou": OrnsteinUhlenbeck, "planner": Planner, "intermix": Intermix}
POLICY_PARAMS = {"random": {}, "ou": OU, "planner": PLANNER, "intermix": {**PLANNER, **INTERMIX}}


def episode(task, policy, seed, max_steps=None):
    """One episode from `seed` (environment and policy): obs (T+1, S), actions (T, A), rewards (T,)."""
    env = load(task, seed)
    act = POLICIES[policy](env, np.random.default_rng(seed))
    ts = env.reset()
    obs, actions, rewards = [state(env.physics)], [], []
    while not ts.last() and (max_steps is None or len(actions) < max_steps):
        a = act(env)
        ts = env.step(a)
        obs.append(state(env.physics))
        actions.append(np.asarray(a, dtype=np.float32))
        rewards.append(ts.reward or 0.0)
    return np.stack(obs), np.stack(actions), np.asarray(rewards, dtype=np.float32)
