//! dm_control's planar bodies (cheetah, hopper, walker), printed by
//! `scripts/planar-bodies.py` from MuJoCo 4.0.1 and dm_control 1.0.52 (which checks
//! them against MuJoCo's kinematics first). Do not edit: rerun the script.

use super::planar::{Body, Joint, Kind};

/// cheetah: torso, bthigh, bshin, bfoot, fthigh, fshin, ffoot.
pub const CHEETAH_BODIES: [Body; 7] = [
    Body {
        parent: None,
        pos: [0.0, 0.7],
        angle: 0.0,
        com: [0.152389878, 0.025398313],
        mass: 6.25020921,
    },
    Body {
        parent: Some(0),
        pos: [-0.5, 0.0],
        angle: 0.0,
        com: [0.1, -0.13],
        mass: 1.54351464,
    },
    Body {
        parent: Some(1),
        pos: [0.16, -0.25],
        angle: 0.0,
        com: [-0.14, -0.07],
        mass: 1.5874477,
    },
    Body {
        parent: Some(2),
        pos: [-0.28, -0.14],
        angle: 0.0,
        com: [0.03, -0.097],
        mass: 1.09539749,
    },
    Body {
        parent: Some(0),
        pos: [0.5, 0.0],
        angle: 0.0,
        com: [-0.07, -0.12],
        mass: 1.43807531,
    },
    Body {
        parent: Some(4),
        pos: [-0.14, -0.24],
        angle: 0.0,
        com: [0.065, -0.09],
        mass: 1.20083682,
    },
    Body {
        parent: Some(5),
        pos: [0.13, -0.18],
        angle: 0.0,
        com: [0.045, -0.07],
        mass: 0.884518828,
    },
];
/// cheetah's joints, in qpos order.
pub const CHEETAH_JOINTS: [Joint; 9] = [
    Joint {
        body: 0,
        kind: Kind::SlideX,
        anchor: [0.0, 0.0],
        sign: 1.0,
    },
    Joint {
        body: 0,
        kind: Kind::SlideZ,
        anchor: [0.0, 0.0],
        sign: 1.0,
    },
    Joint {
        body: 0,
        kind: Kind::Hinge,
        anchor: [0.0, 0.0],
        sign: 1.0,
    },
    Joint {
        body: 1,
        kind: Kind::Hinge,
        anchor: [0.0, 0.0],
        sign: 1.0,
    },
    Joint {
        body: 2,
        kind: Kind::Hinge,
        anchor: [0.0, 0.0],
        sign: 1.0,
    },
    Joint {
        body: 3,
        kind: Kind::Hinge,
        anchor: [0.0, 0.0],
        sign: 1.0,
    },
    Joint {
        body: 4,
        kind: Kind::Hinge,
        anchor: [0.0, 0.0],
        sign: 1.0,
    },
    Joint {
        body: 5,
        kind: Kind::Hinge,
        anchor: [0.0, 0.0],
        sign: 1.0,
    },
    Joint {
        body: 6,
        kind: Kind::Hinge,
        anchor: [0.0, 0.0],
        sign: 1.0,
    },
];

/// hopper: torso, pelvis, thigh, calf, foot.
pub const HOPPER_BODIES: [Body; 5] = [
    Body {
        parent: None,
        pos: [0.0, 1.0],
        angle: 0.0,
        com: [0.00745552058, 0.0788898368],
        mass: 4.82838353,
    },
    Body {
        parent: Some(0),
        pos: [0.0, -0.05],
        angle: 0.0,
        com: [0.0, -0.075],
        mass: 3.14133085,
    },
    Body {
        parent: Some(1),
        pos: [0.0, -0.2],
        angle: 0.0,
        com: [0.0, -0.165],
        mass: 1.92684349,
    },
    Body {
        parent: Some(2),
        pos: [0.0, -0.33],
        angle: 0.0,
        com: [0.0, -0.16],
        mass: 1.01787602,
    },
    Body {
        parent: Some(3),
        pos: [0.0, -0.32],
        angle: 0.0,
        com: [0.045, 0.0],
        mass: 1.52471963,
    },
];
/// hopper's joints, in qpos order.
pub const HOPPER_JOINTS: [Joint; 7] = [
    Joint {
        body: 0,
        kind: Kind::SlideX,
        anchor: [0.0, 0.0],
        sign: 1.0,
    },
    Joint {
        body: 0,
        kind: Kind::SlideZ,
        anchor: [0.0, 0.0],
        sign: 1.0,
    },
    Joint {
        body: 0,
        kind: Kind::Hinge,
        anchor: [0.0, 0.0],
        sign: 1.0,
    },
    Joint {
        body: 1,
        kind: Kind::Hinge,
        anchor: [0.0, 0.0],
        sign: 1.0,
    },
    Joint {
        body: 2,
        kind: Kind::Hinge,
        anchor: [0.0, 0.0],
        sign: 1.0,
    },
    Joint {
        body: 3,
        kind: Kind::Hinge,
        anchor: [0.0, 0.0],
        sign: 1.0,
    },
    Joint {
        body: 4,
        kind: Kind::Hinge,
        anchor: [0.0, 0.0],
        sign: 1.0,
    },
];

/// walker: torso, right_thigh, right_leg, right_foot, left_thigh, left_leg, left_foot.
pub const WALKER_BODIES: [Body; 7] = [
    Body {
        parent: None,
        pos: [0.0, 1.3],
        angle: 0.0,
        com: [0.0, 0.0],
        mass: 10.6730374,
    },
    Body {
        parent: Some(0),
        pos: [0.0, -0.3],
        angle: 0.0,
        com: [0.0, -0.225],
        mass: 4.05789051,
    },
    Body {
        parent: Some(1),
        pos: [0.0, -0.7],
        angle: 0.0,
        com: [0.0, 0.0],
        mass: 2.7813567,
    },
    Body {
        parent: Some(2),
        pos: [0.06, -0.25],
        angle: 0.0,
        com: [0.0, 0.0],
        mass: 2.0943951,
    },
    Body {
        parent: Some(0),
        pos: [0.0, -0.3],
        angle: 0.0,
        com: [0.0, -0.225],
        mass: 4.05789051,
    },
    Body {
        parent: Some(4),
        pos: [0.0, -0.7],
        angle: 0.0,
        com: [0.0, 0.0],
        mass: 2.7813567,
    },
    Body {
        parent: Some(5),
        pos: [0.06, -0.25],
        angle: 0.0,
        com: [0.0, 0.0],
        mass: 2.0943951,
    },
];
/// walker's joints, in qpos order.
pub const WALKER_JOINTS: [Joint; 9] = [
    Joint {
        body: 0,
        kind: Kind::SlideZ,
        anchor: [0.0, 0.0],
        sign: 1.0,
    },
    Joint {
        body: 0,
        kind: Kind::SlideX,
        anchor: [0.0, 0.0],
        sign: 1.0,
    },
    Joint {
        body: 0,
        kind: Kind::Hinge,
        anchor: [0.0, 0.0],
        sign: 1.0,
    },
    Joint {
        body: 1,
        kind: Kind::Hinge,
        anchor: [0.0, 0.0],
        sign: -1.0,
    },
    Joint {
        body: 2,
        kind: Kind::Hinge,
        anchor: [0.0, 0.25],
        sign: -1.0,
    },
    Joint {
        body: 3,
        kind: Kind::Hinge,
        anchor: [-0.06, 0.0],
        sign: -1.0,
    },
    Joint {
        body: 4,
        kind: Kind::Hinge,
        anchor: [0.0, 0.0],
        sign: -1.0,
    },
    Joint {
        body: 5,
        kind: Kind::Hinge,
        anchor: [0.0, 0.25],
        sign: -1.0,
    },
    Joint {
        body: 6,
        kind: Kind::Hinge,
        anchor: [-0.06, 0.0],
        sign: -1.0,
    },
];
