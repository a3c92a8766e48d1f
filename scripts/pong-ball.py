"""How far one frame determines where Pong's ball is one step later (issue 23's ball bar).

Reads the first 10 training episodes of data/pong, finds the ball by its colour (dpwm::objects'
BALL) in consecutive frames, and reports its displacement per step and how well a single guess
from the ball's position alone (its 16-px cell: the most frequent direction there, moved by that
direction's median step) lands within 4 px. `.venv/bin/python scripts/pong-ball.py [DATA]`.
"""
import glob
import sys

import numpy as np

BALL = np.array([236, 236, 236], np.uint8)


def ball(frame):
    ys, xs = np.nonzero(np.all(frame == BALL, axis=-1))
    return (ys.mean(), xs.mean()) if len(ys) else None


def main():
    data = sys.argv[1] if len(sys.argv) > 1 else "data/pong"
    cells = {}
    for f in sorted(glob.glob(f"{data}/train/*.npz"))[:10]:
        pos = [ball(o) for o in np.load(f)["obs"]]
        for a, b in zip(pos, pos[1:]):
            if a is not None and b is not None:
                cell = (int(a[0] // 16), int(a[1] // 16))
                cells.setdefault(cell, []).append((b[0] - a[0], b[1] - a[1]))
    steps = np.concatenate([np.hypot(*np.array(v).T) for v in cells.values()])
    hit = 0
    for v in cells.values():
        v = np.array(v)
        keys = [tuple(k) for k in np.sign(v).astype(int)]
        best = max(set(keys), key=keys.count)
        guess = np.median(v[[k == best for k in keys]], axis=0)
        hit += np.sum(np.hypot(*(v - guess).T) <= 4)
    print(f"{len(steps)} steps with the ball in both frames: displacement median {np.median(steps):.1f} px, "
          f"> 4 px in {np.mean(steps > 4):.0%}")
    print(f"one guess from the ball's position alone within 4 px: {hit / len(steps):.0%}")


if __name__ == "__main__":
    main()
