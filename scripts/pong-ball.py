"""How far one frame determines where Pong's ball is one step later (issue 23's ball bar), and how
far two frames determine it K steps later (issue 42's reference for `model.ball_track`).

Reads the first 10 training episodes of DATA (default data/pong), finds the ball by its colour
(dpwm::objects' BALL) in consecutive frames, and reports its displacement per step and how well a
single guess from the ball's position alone (its 16-px cell: the most frequent direction there,
moved by that direction's median step) lands within 4 px. Then, on 1000 windows per K drawn
(seed 0) from DATA's evaluation episodes, how often the straight line of `dpwm::track` from
`o_{t−1}, o_t` (`p_t + K v`, its row reflected at rows 0 and H − 1) lands within 4 px of the
ball at `t + K`, among the windows whose `o_{t+K}` shows one (no model: the course alone); and
the same with its column reflected at the paddles' faces as well.
`.venv/bin/python scripts/pong-ball.py [DATA]`.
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


def fold(y, top):
    u = y % (2 * top)
    return 2 * top - u if u > top else u


def straight_line(data, ks=(1, 2, 4, 16, 100), windows=1000, paddles=None):
    episodes = [np.load(f)["obs"] for f in sorted(glob.glob(f"{data}/eval/*.npz"))]
    rng = np.random.default_rng(0)
    top = episodes[0].shape[1] - 1
    shares = []
    for k in ks:
        hit = shown = 0
        for _ in range(windows):
            obs = episodes[rng.integers(len(episodes))]
            t = int(rng.integers(1, len(obs) - k))
            before, now, then = ball(obs[t - 1]), ball(obs[t]), ball(obs[t + k])
            if then is None:
                continue
            shown += 1
            if now is None:
                continue
            v = (now[0] - before[0], now[1] - before[1]) if before is not None else (0.0, 0.0)
            y, x = fold(now[0] + k * v[0], top), now[1] + k * v[1]
            if paddles is not None:  # the column reflected at the paddles' faces too
                x = paddles[0] + fold(x - paddles[0], paddles[1] - paddles[0])
            hit += np.hypot(y - then[0], x - then[1]) <= 4
        shares.append(f"K = {k}: {hit / shown:.0%}")
    what = "" if paddles is None else f", its column reflected at columns {paddles[0]} and {paddles[1]}"
    print(f"the straight line from two frames{what}, within 4 px ({data}/eval): " + ", ".join(shares))


if __name__ == "__main__":
    main()
    data = sys.argv[1] if len(sys.argv) > 1 else "data/pong"
    straight_line(data)
    # The paddles' faces (dpwm::objects' columns 16..20 and 140..144) less half the ball's width.
    straight_line(data, paddles=(20.5, 139.5))
