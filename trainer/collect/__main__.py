"""python -m collect {dmc,pong} ... — writes one dataset directory (docs/data-format.md)."""

import argparse
import os
import sys
import warnings

from . import common

# dm_control imports its renderer, which warns on a headless machine; we never render.
warnings.filterwarnings("ignore", message=".*DISPLAY.*")

EXAMPLES = """examples:
  python -m collect dmc --task cheetah-run --policy random --episodes 100 --seed 0 --out data/dmc/cheetah-run/random
  python -m collect pong --episodes 20 --eval-episodes 4 --seed 0 --out data/pong"""


def require(*modules):
    missing = []
    for m in modules:
        try:
            __import__(m)
        except ImportError:
            missing.append(m)
    if missing:
        here = os.path.dirname(__file__)
        sys.exit(
            f"collect: error: missing Python package(s): {', '.join(missing)}; "
            f"install them with: pip install -r {os.path.join(here, 'requirements.txt')}"
        )


class Parser(argparse.ArgumentParser):
    """argparse with its errors on one line (no usage block): `collect: error: ...`."""

    def error(self, message):
        sys.exit(f"collect: error: {message} (see --help)")


def bounded(lo, hi, why=""):
    """An argparse type: an integer in lo..=hi."""

    def parse(text):
        try:
            v = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not an integer")
        if not lo <= v <= hi:
            raise argparse.ArgumentTypeError(f"{v} is outside {lo}..={hi}{why}")
        return v

    return parse


# Episode seeds are seed · 10^6 + i (evaluation: + 500 000), and the simulators take 32-bit seeds.
MAX_SEED = (2**32 - 1_000_000) // 1_000_000
SEED_WHY = " (episode seeds seed·10^6 + i must fit the simulators' 32-bit seeds)"


def main(argv=None):
    try:
        collect(argv)
    except KeyboardInterrupt:
        sys.exit("collect: interrupted (episodes written so far are complete files; no meta.json yet)")
    except Exception as e:  # one line, not a traceback; DPWM_DEBUG=1 shows it
        if os.environ.get("DPWM_DEBUG"):
            raise
        sys.exit(f"collect: error: {type(e).__name__}: {e} (DPWM_DEBUG=1 shows the traceback)")


# dmc.TASKS' names (dmc imports the simulators, which argparse must not wait for).
DMC_TASKS = ["cheetah-run", "humanoid-walk", "hopper-hop", "walker-run"]


def collect(argv):
    p = Parser(prog="python -m collect", epilog=EXAMPLES, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="source", required=True)
    d = sub.add_parser("dmc", help="DeepMind Control physics states")
    d.add_argument("--task", required=True, choices=DMC_TASKS)
    d.add_argument("--policy", default="random", choices=["random", "ou", "planner", "intermix"])
    steps = bounded(1, 1_000_000)
    d.add_argument("--max-steps", type=steps, default=None, help="cut episodes short (tests)")
    g = sub.add_parser("pong", help="ALE Pong frames, chase-ball heuristic")
    g.add_argument("--max-steps", type=steps, default=2000, help="steps per episode at most")
    episodes = bounded(1, 500_000)
    for s in (d, g):
        s.add_argument("--episodes", type=episodes, default=100, help="training episodes")
        s.add_argument("--eval-episodes", type=episodes, default=None, help="evaluation episodes (default: episodes/10, at least 1)")
        s.add_argument("--seed", type=bounded(0, MAX_SEED, SEED_WHY), default=0, help=f"0..={MAX_SEED}")
        s.add_argument("--out", required=True)
    v = sub.add_parser("serve", help="one dm_control environment stepped over JSON lines (dpwm plan)")
    v.add_argument("--task", required=True, choices=DMC_TASKS)
    v.add_argument("--out", required=True, help="where saved episodes and meta.json go")
    m = sub.add_parser("merge", help="one dataset of several datasets' training episodes")
    m.add_argument("sources", nargs="+", help="dataset directories (the first one's eval split is kept)")
    m.add_argument("--out", required=True)
    args = p.parse_args(argv)
    if args.source in ("serve", "merge"):
        require("numpy", "mujoco", "dm_control")
        from . import serve

        return serve.serve(args.task, args.out) if args.source == "serve" else serve.merge(args.out, args.sources)
    n_eval = args.eval_episodes if args.eval_episodes is not None else max(1, args.episodes // 10)
    train, evals = common.split_seeds(args.seed, args.episodes, n_eval)
    if args.source == "dmc":
        require("numpy", "mujoco", "dm_control")
        from . import dmc

        collect_dmc(args, dmc, train, evals)
    else:
        require("numpy", "ale_py", "gymnasium")
        from . import pong

        collect_pong(args, pong, train, evals)


def run_splits(args, seeds, make_episode, meta):
    """Writes every episode of both splits, then meta.json (last, so a crash leaves no dataset)."""
    os.makedirs(args.out, exist_ok=True)
    total = len(seeds[0]) + len(seeds[1])
    progress = common.Progress(total, f"collect {args.out}")
    steps = 0
    for split, split_seeds in zip(["train", "eval"], seeds):
        os.makedirs(os.path.join(args.out, split), exist_ok=True)
        meta["splits"][split] = []
        for i, seed in enumerate(split_seeds):
            arrays, info = make_episode(seed)
            name = f"{split}/ep_{i:05d}.npz"
            sha = common.save_episode(os.path.join(args.out, name), seed=seed, **arrays)
            n = len(arrays["actions"])
            steps += n
            meta["splits"][split].append({"file": name, "seed": seed, "steps": n, "sha256": sha, **info})
            progress.update(1, f"{steps} steps")
    seconds = progress.close()
    meta["collection"] = {"seconds": round(seconds, 2), "steps": steps, "steps_per_second": round(steps / seconds, 1)}
    common.write_meta(args.out, meta)
    print(f"wrote {total} episodes ({steps} steps) to {args.out} in {seconds:.1f}s ({steps / seconds:.0f} steps/s)")


def collect_dmc(args, dmc, train, evals):
    meta = dmc.meta(args.task, args.policy, dmc.POLICY_PARAMS[args.policy], args.seed)

    def make(seed):
        obs, actions, rewards = dmc.episode(args.task, args.policy, seed, args.max_steps)
        return {"obs": obs, "actions": actions, "rewards": rewards}, {"return": round(float(rewards.sum()), 3)}

    run_splits(args, (train, evals), make, meta)


def collect_pong(args, pong, train, evals):
    meta = {
        "format_version": common.FORMAT_VERSION,
        "source": "ale",
        "env": "pong",
        "policy": "chase-ball",
        "policy_params": pong.HEURISTIC,
        "seed": args.seed,
        "obs": {"dtype": "uint8", "shape": [160, 160, 3], "layout": "HWC RGB, rows 34..194 of the ALE screen"},
        "actions": {"type": "discrete", "dtype": "uint8", "n": 4, "names": ["NOOP", "FIRE", "RIGHT", "LEFT"]},
        "frameskip": 4,
        "repeat_action_probability": 0.0,
        "max_steps": args.max_steps,
        "versions": common.versions("numpy", "ale-py", "gymnasium"),
        "splits": {},
    }

    def make(seed):
        obs, actions, rewards, score = pong.episode(seed, args.max_steps)
        return {"obs": obs, "actions": actions, "rewards": rewards}, {"score": [int(s) for s in score]}

    run_splits(args, (train, evals), make, meta)


if __name__ == "__main__":
    main()
