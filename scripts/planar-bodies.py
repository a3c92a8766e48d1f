"""Prints the planar body trees of dm_control's cheetah, hopper and walker as the Rust tables of
crates/dpwm/src/reward/bodies.rs, after checking that the planar kinematics those tables feed
(the same algorithm as reward/planar.rs) reproduces MuJoCo's body positions and the torso's
subtree centre-of-mass velocity on random states.

    .venv/bin/python scripts/planar-bodies.py > crates/dpwm/src/reward/bodies.rs
    .venv/bin/python scripts/planar-bodies.py --fixture > crates/dpwm/tests/rewards.json

`--fixture` prints instead random states of each task with dm_control's reward for each, which
crates/dpwm/tests/reward.rs holds the Rust reward to.
"""

import sys
import warnings

import numpy as np

warnings.filterwarnings("ignore")
from dm_control import suite  # noqa: E402

DOMAINS = {"cheetah": "run", "hopper": "hop", "walker": "run"}
SLIDE_X, SLIDE_Z, HINGE = 0, 1, 2


def angle_y(quat):
    """The angle of a rotation about y, refusing any other rotation."""
    w, x, y, z = quat
    assert abs(x) < 1e-9 and abs(z) < 1e-9, quat
    return 2 * np.arctan2(y, w)


def tree(physics):
    """Bodies (parent, pos, angle, ipos, mass) and joints (body, kind, anchor) in the xz plane."""
    m = physics.model
    bodies = []
    for b in range(1, m.nbody):  # 0 is the world
        bodies.append((int(m.body_parentid[b]) - 1, m.body_pos[b][[0, 2]], angle_y(m.body_quat[b]),
                       m.body_ipos[b][[0, 2]], float(m.body_mass[b])))
    joints = []
    for j in range(m.njnt):
        axis = m.jnt_axis[j]
        if m.jnt_type[j] == 2:  # slide
            kind = SLIDE_X if abs(axis[0]) == 1 else SLIDE_Z
            assert abs(axis[[0, 2]]).sum() == 1
        else:
            assert m.jnt_type[j] == 3 and abs(axis[1]) == 1, (j, axis)
            kind = HINGE
        assert m.jnt_qposadr[j] == j and m.qpos0[j] == 0
        sign = float(axis[1]) if kind == HINGE else float(axis[[0, 2]].sum())
        joints.append((int(m.jnt_bodyid[j]) - 1, kind, m.jnt_pos[j][[0, 2]], sign))
    return bodies, joints


def rot(t, v):
    c, s = np.cos(t), np.sin(t)
    return np.array([c * v[0] + s * v[1], -s * v[0] + c * v[1]])


def kinematics(bodies, joints, q):
    """World position and angle of each body frame, and of each body's centre of mass."""
    pos, ang = [], []
    for b, (parent, p, a, _, _) in enumerate(bodies):
        x, t = (np.zeros(2), 0.0) if parent < 0 else (pos[parent], ang[parent])
        x, t = x + rot(t, p), t + a
        for j, (jb, kind, anchor, sign) in enumerate(joints):
            if jb != b:
                continue
            if kind == HINGE:
                pivot = x + rot(t, anchor)
                t = t + sign * q[j]
                x = pivot - rot(t, anchor)
            else:
                x = x + rot(t, np.array([1.0, 0.0]) if kind == SLIDE_X else np.array([0.0, 1.0])) * sign * q[j]
        pos.append(x)
        ang.append(t)
    com = [pos[b] + rot(ang[b], bodies[b][3]) for b in range(len(bodies))]
    return np.array(pos), np.array(com)


def com_velocity(bodies, joints, q, v, h=1e-4):
    mass = np.array([b[4] for b in bodies])
    com = lambda q: (kinematics(bodies, joints, q)[1] * mass[:, None]).sum(0) / mass.sum()
    return (com(q + h * v) - com(q - h * v)) / (2 * h)


def check(domain, physics, bodies, joints):
    rng = np.random.default_rng(0)
    worst = [0.0, 0.0, 0.0]
    for _ in range(200):
        n = physics.model.nq
        q = rng.uniform(-1, 1, n)
        v = rng.normal(0, 3, n)
        with physics.reset_context():
            physics.data.qpos[:] = q
            physics.data.qvel[:] = v
        pos, com = kinematics(bodies, joints, q)
        worst[0] = max(worst[0], abs(pos - physics.data.xpos[1:][:, [0, 2]]).max())
        worst[1] = max(worst[1], abs(com - physics.data.xipos[1:][:, [0, 2]]).max())
        vel = com_velocity(bodies, joints, q, v)
        worst[2] = max(worst[2], abs(vel[0] - physics.named.data.sensordata["torso_subtreelinvel"][0]))
    assert max(worst) < 1e-5, (domain, worst)
    return worst


def rust(v):
    return f"{v:.9}" if v == v else "f64::NAN"


def fixture():
    """Random states around each task's rewarded region, with the task's own reward."""
    import json

    rng = np.random.default_rng(1)
    out = {}
    for domain, task in DOMAINS.items():
        env = suite.load(domain, task, task_kwargs={"random": 0})
        physics, rows = env.physics, []
        names = list(physics.named.data.qpos.axes.row.names)
        for i in range(64):
            q = rng.uniform(-0.4, 0.4, physics.model.nq)
            v = rng.normal(0, 1, physics.model.nv)
            v[names.index("rootx")] = rng.uniform(-2, 14)  # slow to beyond every task's top speed
            q[names.index("rootz")] = rng.uniform(-0.8, 0.3)
            with physics.reset_context():
                physics.data.qpos[:] = q
                physics.data.qvel[:] = v
            state = np.concatenate([q, v]).astype(np.float32)
            with physics.reset_context():  # the reward of the f32 state the fixture stores
                physics.data.qpos[:] = state[: len(q)]
                physics.data.qvel[:] = state[len(q):]
            rows.append({"state": state.tolist(), "reward": float(env.task.get_reward(physics))})
        out[f"{domain}-{task}"] = rows
    print(json.dumps(out))


def main():
    if "--fixture" in sys.argv:
        return fixture()
    out = ["//! dm_control's planar bodies (cheetah, hopper, walker), printed by",
           "//! `scripts/planar-bodies.py` from MuJoCo 4.0.1 and dm_control 1.0.52 (which checks",
           "//! them against MuJoCo's kinematics first). Do not edit: rerun the script.", "",
           "use super::planar::{Body, Joint, Kind};", ""]
    for domain, task in DOMAINS.items():
        physics = suite.load(domain, task, task_kwargs={"random": 0}).physics
        bodies, joints = tree(physics)
        worst = check(domain, physics, bodies, joints)
        print(f"{domain}: max |Δ| body {worst[0]:.1e}, com {worst[1]:.1e}, com velocity {worst[2]:.1e}", file=sys.stderr)
        names = [physics.model.body(b + 1).name for b in range(len(bodies))]
        out.append(f"/// {domain}: {', '.join(names)}.")
        out.append(f"pub const {domain.upper()}_BODIES: [Body; {len(bodies)}] = [")
        for parent, p, a, ip, mass in bodies:
            parent = "None" if parent < 0 else f"Some({parent})"
            out.append(f"    Body {{ parent: {parent}, pos: [{rust(p[0])}, {rust(p[1])}], angle: {rust(a)}, "
                       f"com: [{rust(ip[0])}, {rust(ip[1])}], mass: {rust(mass)} }},")
        out.append("];")
        kinds = {SLIDE_X: "Kind::SlideX", SLIDE_Z: "Kind::SlideZ", HINGE: "Kind::Hinge"}
        out.append(f"/// {domain}'s joints, in qpos order.")
        out.append(f"pub const {domain.upper()}_JOINTS: [Joint; {len(joints)}] = [")
        for b, kind, anchor, sign in joints:
            out.append(f"    Joint {{ body: {b}, kind: {kinds[kind]}, anchor: [{rust(anchor[0])}, {rust(anchor[1])}], sign: {rust(sign)} }},")
        out.append("];")
        out.append("")
    print("\n".join(out).rstrip())


if __name__ == "__main__":
    main()
