//! The cross-target golden fixtures in `tests/golden/`, shared by the native test
//! (`crates/dpwm/tests/golden.rs`, which writes them) and the wasm test
//! (`crates/dpwm-wasm/tests/golden.rs`); the Node test reads the same files from JS.
//!
//! Each fixture `NAME` is two files: `NAME.safetensors`, a weights file as `dpwm train` writes
//! it, and `NAME.io.safetensors`, the inputs and the native outputs:
//! - `obs`: one raw observation (F32 state, or U8 `H×W×3` RGB frame);
//! - `actions.K{k}` (F32, `k × step`, discrete actions as whole numbers) for each `k` in
//!   [`HORIZONS`], and `actions.prefix`;
//! - `pred.K{k}`: `Model::predict` (F32: raw state, or `C×H×W` frame in `[0, 1]`);
//! - `pred.prefix`: `Model::predict_prefixes` on `actions.prefix`;
//! - `rgba.K{k}`, `rgba.prefix`: the RGBA bytes the JS API returns (frames only).
//!
//! and `NAME.exact.safetensors`, the same outputs (`pred.*`, `rgba.*`) in exact mode
//! ([`dpwm::Numerics::Exact`]), which every target must reproduce bit for bit ([`first_bit_difference`]).
#![allow(dead_code)] // each test uses a subset

use std::collections::BTreeMap;

use dpwm::rng::Rng;
use dpwm::{ActionSpace, Model, ObsSpace, Observation};
use safetensors::{Dtype, SafeTensors, tensor::TensorView};

/// The fixtures, by file stem.
/// `two-frame-dpwm` is the pixel DPWM reading two frames (`frames = 2`); `skip-dpwm` reads two
/// and has a skip path from `E`'s third block to `D` (`skip = 3`), as the demo's model.
/// `recipe-dpwm` and `recipe-pixel-dpwm` have the `cpu-recipe` preset's options (the state one's
/// gated residual, the horizon code, the last token, the causal window), the pixel one also the
/// demo's two frames and skip path. `ball-dpwm` is `recipe-pixel-dpwm` with a ball head
/// (`ball = true`, drawn at its seeded guess); `track-dpwm` that head reading the ball's course
/// (`ball_track = true`).
pub const NAMES: [&str; 11] = [
    "state-dpwm",
    "pixel-dpwm",
    "adm",
    "one-step",
    "mosim",
    "two-frame-dpwm",
    "skip-dpwm",
    "recipe-dpwm",
    "recipe-pixel-dpwm",
    "ball-dpwm",
    "track-dpwm",
];
/// Endpoint horizons of every fixture: below, at and well above the attention window.
pub const HORIZONS: [usize; 4] = [1, 7, 20, 100];

/// One stored array.
#[derive(Clone, Debug, PartialEq)]
pub enum Values {
    F32(Vec<f32>),
    U8(Vec<u8>),
}

impl Values {
    pub fn f32(&self) -> &[f32] {
        match self {
            Values::F32(v) => v,
            Values::U8(_) => panic!("expected F32 values"),
        }
    }
    pub fn u8(&self) -> &[u8] {
        match self {
            Values::U8(v) => v,
            Values::F32(_) => panic!("expected U8 values"),
        }
    }
}

/// The named arrays of one `NAME.io.safetensors` file.
pub type Io = BTreeMap<String, Values>;

pub fn parse(bytes: &[u8]) -> Io {
    let file = SafeTensors::deserialize(bytes).expect("a safetensors fixture");
    file.tensors()
        .into_iter()
        .map(|(name, view)| {
            let data = view.data();
            let values = match view.dtype() {
                Dtype::F32 => Values::F32(
                    data.chunks_exact(4)
                        .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
                        .collect(),
                ),
                Dtype::U8 => Values::U8(data.to_vec()),
                other => panic!("fixture tensor {name}: unexpected dtype {other:?}"),
            };
            (name, values)
        })
        .collect()
}

pub fn serialize(io: &Io) -> Vec<u8> {
    let bytes: Vec<(String, Dtype, Vec<u8>)> = io
        .iter()
        .map(|(name, v)| match v {
            Values::F32(v) => (
                name.clone(),
                Dtype::F32,
                v.iter().flat_map(|x| x.to_le_bytes()).collect(),
            ),
            Values::U8(v) => (name.clone(), Dtype::U8, v.clone()),
        })
        .collect();
    let views = bytes.iter().map(|(name, dtype, data)| {
        let n = data.len() / if *dtype == Dtype::F32 { 4 } else { 1 };
        (
            name.clone(),
            TensorView::new(*dtype, vec![n], data).expect("a valid view"),
        )
    });
    safetensors::serialize(views, None).expect("serializable fixture")
}

/// The outputs (`pred.*`, `rgba.*`) of `io`.
pub fn outputs(io: &Io) -> Io {
    let output = |n: &String| n.starts_with("pred.") || n.starts_with("rgba.");
    io.iter()
        .filter(|(n, _)| output(n))
        .map(|(n, v)| (n.clone(), v.clone()))
        .collect()
}

/// The first output of `got` whose bits differ from `want`'s (every output of `want` must be
/// there), as a message; `None` when all are bit-identical.
pub fn first_bit_difference(want: &Io, got: &Io) -> Option<String> {
    for (name, w) in want {
        let Some(g) = got.get(name) else {
            return Some(format!("{name}: missing"));
        };
        let (w, g): (Vec<u32>, Vec<u32>) = match (w, g) {
            (Values::F32(w), Values::F32(g)) => (
                w.iter().map(|x| x.to_bits()).collect(),
                g.iter().map(|x| x.to_bits()).collect(),
            ),
            (Values::U8(w), Values::U8(g)) => (
                w.iter().map(|&x| x as u32).collect(),
                g.iter().map(|&x| x as u32).collect(),
            ),
            _ => return Some(format!("{name}: dtype differs")),
        };
        if w.len() != g.len() {
            return Some(format!("{name}: {} values, want {}", g.len(), w.len()));
        }
        if let Some(i) = (0..w.len()).find(|&i| w[i] != g[i]) {
            return Some(format!("{name}[{i}]: bits {:#x}, want {:#x}", g[i], w[i]));
        }
    }
    None
}

/// Largest `|a − b| / max(1, |a|)` over two equally long arrays (`a` the reference).
pub fn scaled_diff(a: &[f32], b: &[f32]) -> f32 {
    assert_eq!(a.len(), b.len(), "compared arrays differ in length");
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs() / x.abs().max(1.0))
        .fold(0.0, f32::max)
}

/// Allowed `scaled_diff` between targets for fixture `name` after `steps` actions: 1e-6 for
/// DPWM's single forward pass (1e-5 for `track-dpwm`, whose seeded head puts the drawn ball's
/// steep soft box, 4·H per unit of the guess's logit, on pixels of the frame); 1e-6 per step for
/// the autoregressive models, whose rollouts carry (and may amplify) each step's rounding.
pub fn tolerance(name: &str, steps: usize) -> f32 {
    if name == "track-dpwm" {
        1e-5
    } else if name.ends_with("dpwm") {
        1e-6
    } else {
        1e-6 * steps as f32
    }
}

/// Actions behind output `key` (`K{k}` or `prefix`) of a fixture.
pub fn steps(io: &Io, key: &str) -> usize {
    match key.strip_prefix('K') {
        Some(k) => k.parse().expect("a horizon"),
        None => io["actions.prefix"].f32().len() / io["actions.K1"].f32().len(),
    }
}

/// How far (in quantization steps) a value may lie from a rounding boundary `255·v = n + ½` for
/// its byte to flip between targets: float outputs agree to ~3e-7, i.e. ~1e-4 steps.
pub const EDGE: f32 = 1e-3;

/// Compares quantized RGBA frames with the native ones: every byte must be equal, or off by one
/// where the native value (`chw`, `3×H×W` per frame in `[0, 1]`) lies within [`EDGE`] of a
/// rounding boundary; `plane` is `H·W`. Returns how many bytes flipped; `Err` names the first
/// real difference.
pub fn frame_flips(
    chw: &[f32],
    native: &[u8],
    other: &[u8],
    plane: usize,
) -> Result<usize, String> {
    assert_eq!(
        native.len(),
        other.len(),
        "compared frames differ in length"
    );
    assert_eq!(
        chw.len() / 3,
        native.len() / 4,
        "floats and frames differ in length"
    );
    let mut flips = 0;
    for (j, (a, b)) in native.iter().zip(other).enumerate() {
        if a == b {
            continue;
        }
        let (pixel, c) = (j / 4, j % 4);
        let (frame, i) = (pixel / plane, pixel % plane);
        let v = 255.0 * chw[frame * 3 * plane + c * plane + i];
        let edge = (v - v.floor() - 0.5).abs();
        if c == 3 || a.abs_diff(*b) != 1 || edge > EDGE {
            return Err(format!("byte {j}: native {a}, other {b} (255·v = {v})"));
        }
        flips += 1;
    }
    Ok(flips)
}

/// Steps of the `predict_prefixes` input: past the window for states, a short clip for frames.
fn prefix_len(model: &Model) -> usize {
    match model.config().obs() {
        ObsSpace::State { .. } => 30,
        ObsSpace::Pixels { .. } => 3,
    }
}

/// Seeded inputs: a state from N(0, 1) or the model's frames of random bytes, and actions per
/// horizon.
pub fn inputs(model: &Model, seed: u64) -> Io {
    let mut rng = Rng::new(1000 + seed);
    let mut io = Io::new();
    let obs = match model.config().obs() {
        ObsSpace::State { dim } => Values::F32((0..dim).map(|_| rng.normal() as f32).collect()),
        space @ ObsSpace::Pixels { .. } => Values::U8(
            (0..space.numel() * model.config().frames())
                .map(|_| rng.range(0, 255) as u8)
                .collect(),
        ),
    };
    io.insert("obs".into(), obs);
    let mut actions = |k: usize| -> Values {
        Values::F32(match model.config().actions() {
            ActionSpace::Continuous { dim } => (0..k * dim)
                .map(|_| (2.0 * rng.uniform() - 1.0) as f32)
                .collect(),
            ActionSpace::Discrete { n } => (0..k).map(|_| rng.range(0, n - 1) as f32).collect(),
        })
    };
    for k in HORIZONS {
        io.insert(format!("actions.K{k}"), actions(k));
    }
    io.insert("actions.prefix".into(), actions(prefix_len(model)));
    io
}

/// The native outputs for the inputs in `io`, added to it.
pub fn run(model: &Model, io: &mut Io) {
    let obs = match &io["obs"] {
        Values::F32(v) => model.observation(Observation::F32(v)),
        Values::U8(v) => model.observation(Observation::U8(v)),
    }
    .unwrap();
    let frames = matches!(model.config().obs(), ObsSpace::Pixels { .. });
    for k in HORIZONS {
        let pred = model.predict(&obs, &[io[&format!("actions.K{k}")].f32()]);
        let pred = pred.unwrap();
        if frames {
            let rgba = model.frames_rgba(&pred).unwrap();
            io.insert(format!("rgba.K{k}"), Values::U8(rgba));
        }
        io.insert(format!("pred.K{k}"), Values::F32(pred));
    }
    let pred = model.predict_prefixes(&obs, io["actions.prefix"].f32());
    let pred = pred.unwrap();
    if frames {
        let rgba = model.frames_rgba(&pred).unwrap();
        io.insert("rgba.prefix".into(), Values::U8(rgba));
    }
    io.insert("pred.prefix".into(), Values::F32(pred));
}
