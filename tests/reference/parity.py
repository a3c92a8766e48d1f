"""Numerics parity: the PyTorch reference (dpwm_ref.py) against dpwm's native outputs.

Runs the reference on the inputs of the cross-target golden fixtures (tests/golden/, written by
`cargo test -p dpwm --test golden`) and compares with the native outputs stored there. Prints
the maximum absolute difference per fixture and horizon; exits non-zero above 1e-4.
Usage: python tests/reference/parity.py  (torch, safetensors, numpy; `make reference`).
"""

import sys
from pathlib import Path

import torch
from safetensors.torch import load_file

sys.path.insert(0, str(Path(__file__).parent))
from dpwm_ref import load  # noqa: E402

GOLDEN = Path(__file__).parents[1] / "golden"
TOLERANCE = 1e-4
# ADM's reference covers its direct prediction only (K <= m, no backtracking rollout).
CASES = {"state-dpwm": None, "pixel-dpwm": None, "two-frame-dpwm": None, "skip-dpwm": None, "adm": {"K1"}}


def predict(model, meta, obs, actions):
    """One endpoint prediction, in the units the fixtures store."""
    space, acts = meta["config"]["obs"], meta["config"]["actions"]
    if acts["type"] == "continuous":
        a = actions.view(1, -1, acts["dim"])
    else:
        a = actions.round().long().view(1, -1)
    if space["type"] == "pixels":
        h, w, c = space["height"], space["width"], space["channels"]
        # `frames` RGB frames back to back, oldest first, stacked as channels.
        x = obs.view(-1, h, w, c).permute(0, 3, 1, 2).reshape(1, -1, h, w).float().div(255.0)
        return model(x, a).flatten()
    mean, std = (torch.tensor(meta["normalizer"][k]) for k in ("mean", "std"))
    return (model(((obs - mean) / std)[None], a)[0]) * std + mean


def main():
    torch.manual_seed(0)
    worst = 0.0
    print("| fixture | horizon | max abs diff |\n|---|---|---:|")
    for name, only in CASES.items():
        model, meta = load(GOLDEN / f"{name}.safetensors")
        io = load_file(GOLDEN / f"{name}.io.safetensors")
        for key in sorted(k for k in io if k.startswith("actions.")):
            horizon = key.split(".")[1]
            if only is not None and horizon not in only:
                continue
            actions, target = io[key], io[f"pred.{horizon}"]
            with torch.no_grad():
                if horizon == "prefix":  # every prefix 1..T, each an independent query
                    steps = target.numel() // io["pred.K1"].numel()
                    per = actions.numel() // steps
                    out = torch.cat(
                        [predict(model, meta, io["obs"], actions[: t * per]) for t in range(1, steps + 1)]
                    )
                else:
                    out = predict(model, meta, io["obs"], actions)
            diff = (out - target).abs().max().item()
            worst = max(worst, diff)
            print(f"| {name} | {horizon} | {diff:.2e} |")
    print(f"max abs diff {worst:.2e} (tolerance {TOLERANCE:g})")
    sys.exit(0 if worst <= TOLERANCE else 1)


if __name__ == "__main__":
    main()
