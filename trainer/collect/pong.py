"""ALE Pong frames with the chase-ball heuristic (paper Sec. 3.3, "Pixel-Based Discrete Control").

Frames are the RGB screen cropped to rows 34..194 (160×160×3 uint8, no scoreboard or walls),
with frameskip 4 and sticky actions off. Actions are the minimal-set indices 0..3 = NOOP, FIRE,
RIGHT (paddle up), LEFT (paddle down).
"""

import numpy as np

ROWS = (34, 194)
# The chase-ball heuristic and its deliberate miss band, recorded in meta.json.
HEURISTIC = {
    "epsilon": 0.02,  # random actions, or every episode would be identical
    "deadzone": 4,  # |ball y − paddle centre| within which the paddle stays
    "paddle_offset": 8,  # paddle centre = RAM paddle y + offset
    "miss_band": [100, 110],  # ball y values at which the paddle does not move
}
NOOP, UP, DOWN = 0, 2, 3


def make():
    import ale_py
    import gymnasium as gym

    gym.register_envs(ale_py)
    return gym.make("ALE/Pong-v5", frameskip=4, repeat_action_probability=0.0)


def chase_ball(ram):
    """Tracks the ball's y (RAM 54) with the paddle's (RAM 51), except inside the miss band."""
    ball_y, paddle_y = int(ram[54]), int(ram[51])
    lo, hi = HEURISTIC["miss_band"]
    if ball_y == 0 or lo <= ball_y <= hi:
        return NOOP
    centre = paddle_y + HEURISTIC["paddle_offset"]
    if ball_y < centre - HEURISTIC["deadzone"]:
        return UP
    if ball_y > centre + HEURISTIC["deadzone"]:
        return DOWN
    return NOOP


def crop(frame):
    return frame[ROWS[0] : ROWS[1]]


def episode(seed, max_steps):
    """obs (T+1, 160, 160, 3) uint8, actions (T,) uint8, rewards (T,), and the score."""
    env = make()
    rng = np.random.default_rng(seed)
    env.reset(seed=seed)
    ale = env.unwrapped.ale
    # Drop the reset frame (its palette differs from play frames): start after one NOOP.
    frame, *_ = env.step(NOOP)
    obs, actions, rewards, score = [crop(frame)], [], [], [0, 0]
    while len(actions) < max_steps:
        a = chase_ball(ale.getRAM())
        if rng.uniform() < HEURISTIC["epsilon"]:
            a = int(rng.integers(4))
        frame, r, terminated, truncated, _ = env.step(a)
        obs.append(crop(frame))
        actions.append(a)
        rewards.append(r)
        score[0 if r > 0 else 1] += r != 0
        if terminated or truncated:
            break
    env.close()
    return np.stack(obs), np.asarray(actions, np.uint8), np.asarray(rewards, np.float32), score
