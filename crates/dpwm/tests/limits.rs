//! Hostile values (docs/reliability.md): config values outside their bounds are refused by name
//! before anything is allocated, one call's work is bounded, finite inputs never give NaN.

mod common;
use std::collections::HashMap;
use std::time::Instant;

use common::*;
use dpwm::model::{MAX_CALL_QUERIES, MAX_CALL_STEPS, MAX_CALL_VALUES};
use dpwm::rng::Rng;
use dpwm::{Error, Model, Observation};
use safetensors::{SafeTensors, tensor::TensorView};
use serde_json::Value;

/// `bytes` with the metadata's value at JSON pointer `path` replaced by `value`.
fn with_meta(bytes: &[u8], path: &str, value: Value) -> Vec<u8> {
    let file = SafeTensors::deserialize(bytes).unwrap();
    let (_, header) = SafeTensors::read_metadata(bytes).unwrap();
    let mut meta: Value =
        serde_json::from_str(&header.metadata().as_ref().unwrap()["dpwm"]).unwrap();
    *meta.pointer_mut(path).unwrap_or_else(|| panic!("{path}")) = value;
    let tensors = file.tensors();
    let views: Vec<_> = tensors
        .iter()
        .map(|(n, v)| {
            (
                n.clone(),
                TensorView::new(v.dtype(), v.shape().to_vec(), v.data()).unwrap(),
            )
        })
        .collect();
    let header = HashMap::from([("dpwm".to_string(), meta.to_string())]);
    safetensors::serialize(views, Some(header)).unwrap()
}

#[test]
fn config_values_outside_their_bounds_are_refused_by_name() {
    let file = |kind, env| model(kind, "cpu-small", env, 1).to_bytes().unwrap();
    let (state, pixel) = (file("dpwm", "cheetah-run"), file("dpwm", "pong"));
    let (adm, mosim) = (file("adm", "cheetah-run"), file("mosim", "cheetah-run"));
    let humanoid = file("mosim", "humanoid-walk");
    let cases: [(&[u8], &str, Value, &str); 15] = [
        // Found by trainer/tests/fuzz.rs: a humanoid's free joint switched off.
        (
            &humanoid,
            "/config/free_joint",
            false.into(),
            "without a free joint nq must equal nv",
        ),
        (
            &pixel,
            "/config/pixel_codec/groups",
            0.into(),
            "pixel_codec.groups = 0",
        ),
        (
            &adm,
            "/config/res_blocks",
            2147483648u64.into(),
            "res_blocks = 2147483648",
        ),
        (&adm, "/config/m", 0.into(), "m (backtracking length) = 0"),
        (
            &mosim,
            "/config/substeps",
            1_000_000_000.into(),
            "substeps = 1000000000",
        ),
        (
            &mosim,
            "/config/dt",
            1e30.into(),
            "dt = 1e30 is outside 1e-6..=1.0",
        ),
        (
            &mosim,
            "/config/c_net/blocks",
            100000.into(),
            "c_net.blocks = 100000",
        ),
        (
            &state,
            "/config/action_encoder/rope_theta",
            0.into(),
            "rope_theta = 0.0 is outside 1.0..=",
        ),
        (
            &state,
            "/config/action_encoder/heads",
            0.into(),
            "heads = 0",
        ),
        (
            &state,
            "/config/action_encoder/window",
            (1u64 << 40).into(),
            "window",
        ),
        (
            &state,
            "/config/latent",
            1_000_000.into(),
            "latent = 1000000",
        ),
        (
            &state,
            "/config/dynamics/blocks",
            0.into(),
            "dynamics.blocks = 0",
        ),
        (
            &state,
            "/config/obs/dim",
            (1u64 << 33).into(),
            "obs_space.dim",
        ),
        (
            &state,
            "/normalizer/std/3",
            1e-30.into(),
            "normalizer std[3]",
        ),
        (
            &state,
            "/normalizer/mean/0",
            1e30.into(),
            "normalizer mean[0]",
        ),
    ];
    for (bytes, path, value, needle) in cases {
        let bytes = with_meta(bytes, path, value.clone());
        let err = Model::from_bytes(&bytes, &device())
            .unwrap_err()
            .to_string();
        assert!(
            err.contains(needle),
            "{path} = {value}: '{err}' lacks '{needle}'"
        );
    }
    // Every field within its bounds, the whole too large: refused before any allocation.
    let mut big = state.clone();
    for (path, v) in [
        ("/config/dynamics/hidden", 4096),
        ("/config/dynamics/blocks", 64),
    ] {
        big = with_meta(&big, path, v.into());
    }
    let clock = Instant::now();
    let err = Model::from_bytes(&big, &device()).unwrap_err().to_string();
    assert!(err.contains("parameters: more than the 134217728"), "{err}");
    assert!(clock.elapsed().as_secs_f64() < 1.0, "{:?}", clock.elapsed());
}

#[test]
fn an_oversized_file_is_refused_unread() {
    let path = std::env::temp_dir().join(format!("dpwm-huge-{}.safetensors", std::process::id()));
    let file = std::fs::File::create(&path).unwrap();
    file.set_len(dpwm::weights::MAX_FILE_BYTES as u64 + 1)
        .unwrap(); // sparse: no disk used
    let clock = Instant::now();
    let err = Model::load(&path, &device()).unwrap_err().to_string();
    std::fs::remove_file(&path).unwrap();
    assert!(
        err.contains("larger than any model this build reads"),
        "{err}"
    );
    assert!(clock.elapsed().as_secs_f64() < 0.5, "{:?}", clock.elapsed());
}

#[test]
fn one_call_does_bounded_work() {
    let m = model("dpwm", "cpu-small", "cheetah-run", 2);
    let obs = vec![0.1f32; 18];
    let one = vec![0.5f32; 6];
    let work = |r: dpwm::Result<Vec<f32>>| match r {
        Err(Error::TooMuchWork { what, got, max }) => (what, got, max),
        other => panic!("expected a work limit, got {other:?}"),
    };
    let encoded = m.encode(&obs).unwrap();
    let too_many: Vec<&[f32]> = vec![&one; MAX_CALL_QUERIES + 1];
    let (what, got, max) = work(m.predict_encoded(&encoded, &too_many));
    assert_eq!(
        (what.as_str(), got, max),
        ("predictions", MAX_CALL_QUERIES + 1, MAX_CALL_QUERIES)
    );
    assert_eq!(
        m.predict_encoded(&encoded, &too_many[1..]).unwrap().len(),
        MAX_CALL_QUERIES * 18
    );
    // Ragged sequences count padded: one of 1000 steps and 16 of one are 17 000 steps.
    let long = vec![0.5f32; 1000 * 6];
    let mut ragged: Vec<&[f32]> = vec![&one; 16];
    ragged.push(&long);
    let (what, got, max) = work(m.predict_encoded(&encoded, &ragged));
    assert_eq!((got, max), (17 * 1000, MAX_CALL_STEPS), "{what}");
    // Prefixes count their summed lengths: T = 180 fits, 181 does not.
    let prefix = |t: usize| m.predict_prefixes(&obs, &vec![0.5f32; t * 6]);
    assert_eq!(work(prefix(181)).1, 181 * 182 / 2);
    assert_eq!(prefix(180).unwrap().len(), 180 * 18);
    // Frames: at most MAX_CALL_VALUES predicted values (218 Pong frames).
    let pong = model("dpwm", "cpu-small", "pong", 2);
    let s0 = pong.encode(&vec![0.0f32; 3 * 160 * 160]).unwrap();
    let step = [1.0f32];
    let (what, got, _) = work(pong.predict_encoded(&s0, &vec![&step[..]; 219]));
    assert_eq!(
        (what.as_str(), got),
        ("predicted observation values", 219 * 76800)
    );
    const { assert!(219 * 76800 > MAX_CALL_VALUES && 218 * 76800 <= MAX_CALL_VALUES) };
}

/// Ok with every value finite, or a named error: never a NaN returned.
fn finite_or_named(r: dpwm::Result<Vec<f32>>, what: &str) {
    match r {
        Ok(v) => assert!(v.iter().all(|x| x.is_finite()), "{what}: non-finite output"),
        Err(Error::TooLarge { .. } | Error::Diverged { .. }) => {}
        Err(e) => panic!("{what}: unexpected error {e}"),
    }
}

#[test]
fn finite_inputs_give_finite_outputs_or_a_named_error() {
    // A zero quaternion (humanoid's free joint) is no orientation: it stays zero, never NaN.
    let mosim = model("mosim", "cpu-small", "humanoid-walk", 3);
    let pred = mosim
        .predict(&vec![0.0; 55], &[&vec![0.0; 21 * 10]])
        .unwrap();
    assert!(pred.iter().all(|v| v.is_finite()), "{pred:?}");
    for (kind, env, d, a) in [
        ("dpwm", "cheetah-run", 18, 6),
        ("one_step", "cheetah-run", 18, 6),
        ("adm", "cheetah-run", 18, 6),
        ("mosim", "cheetah-run", 18, 6),
        ("mosim", "humanoid-walk", 55, 21),
    ] {
        let m = model(kind, "cpu-small", env, 4);
        for v in [3e38f32, -3e38, 1e6, -1e6, 1e5] {
            let what = format!("{kind} {env} at {v:e}");
            finite_or_named(m.predict(&vec![v; d], &[&vec![0.5; a * 20]]), &what);
            finite_or_named(m.predict(&vec![0.1; d], &[&vec![v; a * 20]]), &what);
        }
        let huge = m.predict(&vec![3e38; d], &[&vec![0.5; a]]).unwrap_err();
        assert!(huge.to_string().contains("outside -1e6..=1e6"), "{huge}");
    }
}

#[test]
fn pixel_models_take_several_frames_back_to_back() {
    let m = model("dpwm", "cpu-small", "pong", 5);
    let mut rng = Rng::new(5);
    let plane = 160 * 160;
    let frames: Vec<u8> = (0..4 * plane * 3)
        .map(|_| rng.range(0, 255) as u8)
        .collect();
    let one = |f: &[u8]| m.observation(Observation::U8(f)).unwrap();
    let each: Vec<f32> = frames.chunks(plane * 3).flat_map(one).collect();
    // Four RGB frames (also the length of three RGBA ones): RGB from plain bytes.
    assert_eq!(m.observation(Observation::U8(&frames)).unwrap(), each);
    assert_eq!(m.encode(&each).unwrap().len(), 4);
    // The same bytes as ImageData gives them: three RGBA frames.
    let rgba = m.observation(Observation::U8Rgba(&frames)).unwrap();
    assert_eq!(rgba.len(), 3 * 3 * plane);
    // Two RGBA frames are unambiguous either way.
    let two = &frames[..2 * plane * 4];
    assert_eq!(
        m.observation(Observation::U8(two)).unwrap(),
        m.observation(Observation::U8Rgba(two)).unwrap()
    );
    let err = m
        .observation(Observation::U8(&frames[..plane * 3 + 1]))
        .unwrap_err();
    assert!(
        err.to_string().contains("one or more 160×160×3 frames"),
        "{err}"
    );
}
