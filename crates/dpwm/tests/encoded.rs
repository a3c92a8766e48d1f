//! `Model::encode` + `Model::predict_encoded` give what `Model::predict` gives, for every model
//! kind, and refuse encodings that do not fit.

mod common;
use common::*;
use dpwm::Error;
use dpwm::rng::Rng;

/// `(kind, env, obs values, action values per step, discrete actions)`.
const CASES: [(&str, &str, usize, usize, Option<usize>); 5] = [
    ("dpwm", "cheetah-run", 18, 6, None),
    ("dpwm", "pong", 3 * 160 * 160, 1, Some(4)),
    ("adm", "hopper-hop", 14, 4, None),
    ("one_step", "walker-run", 18, 6, None),
    ("mosim", "humanoid-walk", 55, 21, None),
];

fn sequence(rng: &mut Rng, k: usize, step: usize, discrete_n: Option<usize>) -> Vec<f32> {
    match discrete_n {
        Some(n) => discrete(rng, k, n),
        None => values(rng, k * step),
    }
}

#[test]
fn encoded_predictions_equal_direct_ones() {
    for (kind, env, d, step, n) in CASES {
        let m = model(kind, "cpu-small", env, 5);
        let mut rng = Rng::new(20);
        let obs: Vec<f32> = values(&mut rng, 2 * d).iter().map(|v| v.abs()).collect();
        let (a, b) = (
            sequence(&mut rng, 9, step, n),
            sequence(&mut rng, 25, step, n),
        );

        // One observation, one sequence: the same computation, the same bits.
        let one = m.encode(&obs[..d]).unwrap();
        assert_eq!(one.len(), 1);
        let direct = m.predict(&obs[..d], &[&a]).unwrap();
        assert_eq!(
            m.predict_encoded(&one, &[&a]).unwrap(),
            direct,
            "{kind} {env}"
        );

        // One observation shared by a batch: as if it were repeated.
        let shared = m.predict_encoded(&one, &[&a, &b]).unwrap();
        let repeated = [&obs[..d], &obs[..d]].concat();
        let diff = max_abs_diff(&shared, &m.predict(&repeated, &[&a, &b]).unwrap());
        assert!(diff < 1e-5, "{kind} {env}: shared vs repeated {diff}");

        // One observation per sequence.
        let both = m.encode(&obs).unwrap();
        let diff = max_abs_diff(
            &m.predict_encoded(&both, &[&a, &b]).unwrap(),
            &m.predict(&obs, &[&a, &b]).unwrap(),
        );
        assert!(diff < 1e-5, "{kind} {env}: per-sequence {diff}");
    }
}

#[test]
fn encodings_that_do_not_fit_are_refused() {
    let m = model("dpwm", "cpu-small", "cheetah-run", 5);
    let mut rng = Rng::new(21);
    let obs = values(&mut rng, 3 * 18);
    let a = values(&mut rng, 10 * 6);
    let three = m.encode(&obs).unwrap();
    match m.predict_encoded(&three, &[&a, &a]) {
        Err(Error::Shape { what, got, .. }) => {
            assert_eq!((what.as_str(), got.as_str()), ("observations", "3"))
        }
        other => panic!("3 encodings for 2 sequences: {other:?}"),
    }
    // Another model's encoding, even of the same shape.
    let other = model("dpwm", "cpu-small", "cheetah-run", 6);
    let err = other.predict_encoded(&three, &[&a, &a, &a]).unwrap_err();
    assert!(
        err.to_string().contains("encoded by another model"),
        "{err}"
    );
    // Metadata identical to `m`'s, other weights: refused too, and the message tells them apart.
    let mut same_meta = model("dpwm", "cpu-small", "cheetah-run", 6);
    same_meta.meta = m.meta.clone();
    assert_eq!(same_meta.meta, m.meta);
    let err = same_meta
        .predict_encoded(&three, &[&a, &a, &a])
        .unwrap_err();
    let message = err.to_string();
    assert!(message.contains("encoded by another model"), "{message}");
    assert!(
        message.contains(&format!("{:016x}", m.fingerprint()))
            && message.contains(&format!("{:016x}", same_meta.fingerprint())),
        "{message}"
    );
    // A copy of the same file accepts them, with the same predictions.
    let copy = dpwm::Model::from_bytes(&m.to_bytes().unwrap(), &m.device).unwrap();
    assert_eq!(copy.fingerprint(), m.fingerprint());
    assert_eq!(
        copy.predict_encoded(&three, &[&a, &a, &a]).unwrap(),
        m.predict_encoded(&three, &[&a, &a, &a]).unwrap()
    );
    // Bad observations are caught at `encode`.
    assert!(matches!(m.encode(&obs[..17]), Err(Error::Shape { .. })));
    assert!(matches!(m.encode(&[]), Err(Error::Shape { .. })));
    let mut nan = obs.clone();
    nan[4] = f32::NAN;
    assert!(m.encode(&nan).is_err());
    // And bad actions at `predict_encoded`.
    assert!(m.predict_encoded(&three, &[]).is_err());
    assert!(
        m.predict_encoded(&three.clone(), &[&a[..5], &a, &a])
            .is_err()
    );
}
