"""Pong's serves in recorded episodes (docs/results.md, "Over every step"): after each point the
ball is gone for a number of steps, then served from the court's centre. Recorded frames hold
the game's colours exactly, so objects are found by them (as scripts/pong-ball.py finds the ball;
a paddle, as `dpwm::objects` counts one, is 4 to 24 rows of its colour in its columns).

    .venv/bin/python scripts/pong-serves.py data/pong-val [data/pong ...]
"""
import sys
from pathlib import Path

import numpy as np

OPPONENT, BALL = np.array([213, 130, 74], np.uint8), np.array([236, 236, 236], np.uint8)


def serves(obs):
    """Per point (a gap of ≥ 10 steps without the ball, not the episode's start): its length,
    where the ball is served and its first step, whether the opponent is found in the gap, and
    whether the serve goes towards the side the ball left by."""
    ball = np.all(obs == BALL, axis=-1)
    rows = (np.all(obs[:, :, 16:20] == OPPONENT, axis=-1).mean(2) > 0.5).sum(1)
    opponent = (rows >= 4) & (rows <= 24)
    present = ball.any((1, 2))
    out, gap = [], 0
    for t in range(1, len(obs) - 1):
        if not present[t]:
            gap += 1
            continue
        if gap >= 10 and t - gap > 1:
            centre = lambda u: np.argwhere(ball[u]).mean(0)
            at = centre(t)
            step = centre(t + 1) - at
            left_by = np.sign(centre(t - gap - 1)[1] - obs.shape[2] / 2)
            out.append((gap, at, step, opponent[t - gap:t].mean(), np.sign(step[1]) == left_by))
        gap = 0
    return out


for data in sys.argv[1:]:
    found = [s for f in sorted(Path(data).glob("*/ep_*.npz")) for s in serves(np.load(f)["obs"])]
    gaps = np.array([s[0] for s in found])
    at = np.array([s[1] for s in found])
    step = np.abs(np.array([s[2] for s in found]))
    opp = np.array([s[3] for s in found])
    towards = np.array([s[4] for s in found])
    print(f"{data}: {len(found)} points; the ball gone for {gaps.min()}–{gaps.max()} steps "
          f"(median {int(np.median(gaps))}), served at rows {at[:, 0].min():.1f}–{at[:, 0].max():.1f}, "
          f"columns {at[:, 1].min():.1f}–{at[:, 1].max():.1f} (median {np.median(at[:, 0]):.1f}, "
          f"{np.median(at[:, 1]):.1f}: `dpwm::track::SERVE`), moving |Δrow|, |Δcolumn| = "
          f"{np.median(step[:, 0]):.0f}, {np.median(step[:, 1]):.0f} px a step (median); "
          f"the opponent's paddle found in {100 * opp.mean():.0f} % of the steps without the ball; "
          f"served towards the side the ball left by in {towards.sum()} of {len(found)}, upwards in "
          f"{(np.array([s[2][0] for s in found]) < 0).sum()}")
