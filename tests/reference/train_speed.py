"""Training throughput of the PyTorch reference: the steps `cargo bench -p dpwm-trainer --bench
train_step` times, in PyTorch CPU eager mode.

DPWM state model on cheetah-run shapes (18-d state, 6-d actions), K ~ U{1..100}, dropout on; and
the Pong pixel DPWM of the demo (preset cpu-recipe: causal window, last token, horizon code; no
dropout), 160×160 frames, K half uniform and half log-uniform up to 400. The batch cut into 4
parts of similar K, each padded to its own longest (as the trainer does); forward, backward,
global gradient clipping at 1.0, Adam. Prints the median samples/s of `--steps` timed steps
after 2 warm-up steps, per preset and thread count.
Usage: python tests/reference/train_speed.py [--threads 1,2] [--steps 10]  (`make bench-torch`)
"""

import argparse
import statistics
import sys
import time
from pathlib import Path

import torch

sys.path.insert(0, str(Path(__file__).parent))
from dpwm_ref import Dpwm  # noqa: E402

CONFIGS = {  # crates/dpwm/src/config presets: cheetah-run shapes, and Pong's
    "paper": dict(latent=256, width=256, d_model=256, layers=5, hidden=512, blocks=10, batch=256),
    "cpu-small": dict(latent=128, width=128, d_model=128, layers=2, hidden=256, blocks=4, batch=64),
    "pong-cpu-recipe": dict(
        latent=128, width=128, d_model=128, layers=2, hidden=256, blocks=4, batch=16, pixels=True
    ),
}


def config(p):
    c = {
        "obs": {"type": "state", "dim": 18},
        "actions": {"type": "continuous", "dim": 6},
        "latent": p["latent"],
        "state_encoder": {"width": p["width"], "layers": 4},
        "action_encoder": {
            "d_model": p["d_model"], "layers": p["layers"], "heads": 4, "ffn_mult": 4,
            "dropout": 0.1, "window": 20, "rope_theta": 10000.0,
        },
        "dynamics": {"hidden": p["hidden"], "blocks": p["blocks"]},
    }
    if p.get("pixels"):
        c["obs"] = {"type": "pixels", "channels": 3, "height": 160, "width": 160}
        c["actions"] = {"type": "discrete", "n": 4}
        c["pixel_codec"] = {"channels": [16, 32, 64, 64, 64], "groups": 8}
        c["action_encoder"].update(dropout=0.0, horizon_code=16, last_token=True, causal=True)
    return c


def horizons(p, gen):
    """K per sample: U{1..100} (states), or the `mix` of uniform and log-uniform to 400 (Pong)."""
    if not p.get("pixels"):
        return torch.randint(1, 101, (p["batch"],), generator=gen).tolist()
    u = torch.rand(p["batch"], generator=gen)
    log_uniform = (torch.rand(p["batch"], generator=gen) * torch.log(torch.tensor(401.0))).exp()
    uniform = torch.randint(1, 401, (p["batch"],), generator=gen)
    return [int(a) if c < 0.5 else min(max(int(b), 1), 400) for a, b, c in zip(uniform, log_uniform, u)]


def parts(p, gen):
    """4 parts of similar K: (obs, padded actions, lengths, target)."""
    ks = sorted(horizons(p, gen))
    size = -(-p["batch"] // 4)
    out = []
    for chunk in (ks[i : i + size] for i in range(0, p["batch"], size)):
        n, t = len(chunk), max(chunk)
        if p.get("pixels"):
            obs, actions = torch.rand(n, 3, 160, 160, generator=gen), torch.randint(0, 4, (n, t), generator=gen)
        else:
            obs, actions = torch.randn(n, 18, generator=gen), torch.rand(n, t, 6, generator=gen) * 2 - 1
        out.append((obs, actions, torch.tensor(chunk), torch.rand_like(obs)))
    return out


def step(model, opt, batch_parts):
    n = sum(target.numel() for *_, target in batch_parts)
    loss = sum(((model(o, a, l) - y) ** 2).sum() for o, a, l, y in batch_parts) / n
    opt.zero_grad()
    loss.backward()
    torch.nn.utils.clip_grad_norm_(model.parameters(), 1.0)
    opt.step()
    return loss.item()


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--threads", default="1,2")
    ap.add_argument("--steps", type=int, default=10)
    ap.add_argument("--presets", default=",".join(CONFIGS), help="comma-separated, of " + ", ".join(CONFIGS))
    args = ap.parse_args()
    print("| preset | batch | threads | samples/s (median) | min–max |\n|---|---:|---:|---:|---|")
    for name in args.presets.split(","):
        p = CONFIGS[name]
        for threads in map(int, args.threads.split(",")):
            torch.set_num_threads(threads)
            torch.manual_seed(0)
            model = Dpwm(config(p)).train()
            opt = torch.optim.Adam(model.parameters(), lr=3e-4, eps=1e-5)
            batch_parts = parts(p, torch.Generator().manual_seed(1))
            rates = []
            for i in range(args.steps + 2):
                start = time.perf_counter()
                step(model, opt, batch_parts)
                if i >= 2:
                    rates.append(p["batch"] / (time.perf_counter() - start))
            print(
                f"| {name} | {p['batch']} | {threads} | {statistics.median(rates):.1f} "
                f"| {min(rates):.1f}–{max(rates):.1f} |",
                flush=True,
            )


if __name__ == "__main__":
    main()
