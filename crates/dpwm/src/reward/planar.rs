//! Kinematics of a planar MuJoCo body tree (every body moves in the `xz` plane, every hinge
//! turns about `±y`): the body frames and centres of mass from `qpos`, as MuJoCo's forward
//! kinematics computes them (`scripts/planar-bodies.py` checks the same algorithm against it).

/// A body: its frame at `pos`, turned by `angle` about `y`, in its parent's frame (the world's
/// for `None`); its centre of mass at `com` in its own frame.
#[derive(Clone, Copy, Debug)]
pub struct Body {
    pub parent: Option<usize>,
    pub pos: [f64; 2],
    pub angle: f64,
    pub com: [f64; 2],
    pub mass: f64,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Kind {
    SlideX,
    SlideZ,
    Hinge,
}

/// A joint of `body`, in `qpos` order: a slide along the body's `x` or `z`, or a hinge about
/// `sign · y` through `anchor` (in the body's frame).
#[derive(Clone, Copy, Debug)]
pub struct Joint {
    pub body: usize,
    pub kind: Kind,
    pub anchor: [f64; 2],
    pub sign: f64,
}

/// `v` turned by `t` about `y`, in `(x, z)`.
fn turn(t: f64, [x, z]: [f64; 2]) -> [f64; 2] {
    let (s, c) = (libm::sin(t), libm::cos(t));
    [c * x + s * z, -s * x + c * z]
}

fn add(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] + b[0], a[1] + b[1]]
}

/// Where a tree's bodies are for joint positions `q`.
pub struct Pose {
    /// Each body frame's origin in the world, `(x, z)`.
    pub origin: Vec<[f64; 2]>,
    /// Each body frame's angle about `y`.
    pub angle: Vec<f64>,
    /// Each body's centre of mass in the world.
    pub com: Vec<[f64; 2]>,
}

impl Pose {
    pub fn new(bodies: &[Body], joints: &[Joint], q: &[f64]) -> Self {
        let (mut origin, mut angle) = (Vec::<[f64; 2]>::new(), Vec::<f64>::new());
        for (b, body) in bodies.iter().enumerate() {
            let (x, t) = body
                .parent
                .map_or(([0.0; 2], 0.0), |p| (origin[p], angle[p]));
            let (mut x, mut t) = (add(x, turn(t, body.pos)), t + body.angle);
            for (joint, &q) in joints.iter().zip(q).filter(|(j, _)| j.body == b) {
                let q = joint.sign * q;
                match joint.kind {
                    Kind::Hinge => {
                        let pivot = add(x, turn(t, joint.anchor));
                        t += q;
                        let arm = turn(t, joint.anchor);
                        x = [pivot[0] - arm[0], pivot[1] - arm[1]];
                    }
                    Kind::SlideX => x = add(x, turn(t, [q, 0.0])),
                    Kind::SlideZ => x = add(x, turn(t, [0.0, q])),
                }
            }
            origin.push(x);
            angle.push(t);
        }
        let com = bodies
            .iter()
            .enumerate()
            .map(|(b, body)| add(origin[b], turn(angle[b], body.com)))
            .collect();
        Self { origin, angle, com }
    }

    /// The centre of mass of the whole tree.
    pub fn centre_of_mass(&self, bodies: &[Body]) -> [f64; 2] {
        let total: f64 = bodies.iter().map(|b| b.mass).sum();
        let sum = (bodies.iter().zip(&self.com))
            .fold([0.0; 2], |s, (b, c)| add(s, [b.mass * c[0], b.mass * c[1]]));
        [sum[0] / total, sum[1] / total]
    }
}

/// The velocity of the tree's centre of mass at joint positions `q` and velocities `v`
/// (MuJoCo's `subtreelinvel` of the root body): the central difference of the centre of mass
/// along `v`, exact to `O(h²)`.
pub fn centre_of_mass_velocity(
    bodies: &[Body],
    joints: &[Joint],
    q: &[f64],
    v: &[f64],
) -> [f64; 2] {
    const H: f64 = 1e-5;
    let at = |s: f64| {
        let q: Vec<f64> = q.iter().zip(v).map(|(q, v)| q + s * v).collect();
        Pose::new(bodies, joints, &q).centre_of_mass(bodies)
    };
    let (a, b) = (at(H), at(-H));
    [(a[0] - b[0]) / (2.0 * H), (a[1] - b[1]) / (2.0 * H)]
}
