//! Bad input gets an error that names the problem, never a panic.

mod common;
use common::*;
use dpwm::{Error, MAX_HORIZON, ModelConfig};

fn err(r: dpwm::Result<Vec<f32>>) -> String {
    r.expect_err("bad input was accepted").to_string()
}

#[test]
fn state_model_input_errors() {
    let m = model("dpwm", "cpu-small", "cheetah-run", 0);
    let obs = vec![0.1f32; 18];
    let a = vec![0.0f32; 6 * 3];
    assert!(err(m.predict(&obs[..17], &[&a])).contains("observations: expected 18 values, got 17"));
    assert!(
        err(m.predict(&obs, &[&a[..5]]))
            .contains("action sequence 0: expected a positive multiple of 6")
    );
    assert!(err(m.predict(&obs, &[&[]])).contains("action sequence 0"));
    assert!(err(m.predict(&obs, &[])).contains("action batch: expected at least one sequence"));
    let mut nan = obs.clone();
    nan[4] = f32::NAN;
    assert!(
        err(m.predict(&nan, &[&a])).contains("observations: value NaN at index 4 is not finite")
    );
    let mut inf = a.clone();
    inf[7] = f32::INFINITY;
    assert!(err(m.predict(&obs, &[&inf])).contains("action sequence 0: value inf at index 7"));
    let long = vec![0.0f32; 6 * (MAX_HORIZON + 1)];
    assert_eq!(
        m.predict(&obs, &[&long]).unwrap_err(),
        Error::Horizon {
            k: MAX_HORIZON + 1,
            max: MAX_HORIZON
        }
    );
}

#[test]
fn pixel_model_input_errors() {
    let m = model("dpwm", "cpu-small", "pong", 0);
    let mut frame = vec![0.5f32; 3 * 160 * 160];
    assert!(
        err(m.predict(&frame, &[&[4.0]]))
            .contains("step 0: 4 is not a discrete action of this model (0..4)")
    );
    assert!(err(m.predict(&frame, &[&[0.0, 1.5]])).contains("step 1: 1.5"));
    assert!(err(m.predict(&frame, &[&[-1.0]])).contains("-1"));
    frame[10] = 1.5;
    assert!(err(m.predict(&frame, &[&[0.0]])).contains("frame value at index 10"));
}

#[test]
fn configs_parse_and_validate() {
    let c = ModelConfig::preset("dpwm", "paper", "cheetah-run").unwrap();
    let ModelConfig::Dpwm(d) = &c else { panic!() };
    // Tab. tab:hparams
    assert_eq!(
        (d.latent, d.state_encoder.width, d.state_encoder.layers),
        (256, 256, 4)
    );
    assert_eq!(d.pixel_codec.channels, [32, 64, 128, 256, 256]);
    let a = &d.action_encoder;
    assert_eq!(
        (
            a.d_model, a.layers, a.heads, a.ffn_mult, a.dropout, a.window
        ),
        (256, 5, 4, 4, 0.1, 20)
    );
    assert_eq!((d.dynamics.hidden, d.dynamics.blocks), (512, 10));
    // TOML with defaults filled in, and JSON round trip.
    let toml = "kind = \"dpwm\"\nobs = { type = \"state\", dim = 18 }\nactions = { type = \"continuous\", dim = 6 }\n";
    assert_eq!(ModelConfig::from_toml(toml).unwrap(), c);
    assert_eq!(
        ModelConfig::from_json(&serde_json::to_string(&c).unwrap()).unwrap(),
        c
    );
    assert!(
        ModelConfig::from_toml("kind = \"gpt\"")
            .unwrap_err()
            .to_string()
            .contains("invalid config")
    );
    assert!(
        ModelConfig::preset("adm", "paper", "pong")
            .unwrap()
            .validate()
            .unwrap_err()
            .to_string()
            .contains("ADM takes state observations")
    );
    assert!(
        ModelConfig::preset("dpwm", "huge", "pong")
            .unwrap_err()
            .to_string()
            .contains("unknown preset 'huge'")
    );
    assert!(
        ModelConfig::preset("dpwm", "paper", "breakout")
            .unwrap_err()
            .to_string()
            .contains("unknown environment 'breakout'")
    );
    let mut odd = d.clone();
    odd.action_encoder.heads = 3;
    assert!(ModelConfig::Dpwm(odd).validate().is_err());
}

#[test]
fn frames_in_user_layouts() {
    use dpwm::Observation;
    let m = model("dpwm", "cpu-small", "pong", 0);
    let (h, w) = (160, 160);
    // A frame with a distinct value per channel: R = 255, G = 0, B = 51.
    let rgb: Vec<u8> = (0..h * w).flat_map(|_| [255u8, 0, 51]).collect();
    let chw = m.observation(Observation::U8(&rgb)).unwrap();
    assert_eq!(chw.len(), 3 * h * w);
    assert_eq!(
        (chw[0], chw[h * w], chw[2 * h * w]),
        (1.0, 0.0, 0.2),
        "channel-first, in [0, 1]"
    );
    let rgba: Vec<u8> = (0..h * w).flat_map(|_| [255u8, 0, 51, 255]).collect();
    assert_eq!(
        m.observation(Observation::U8(&rgba)).unwrap(),
        chw,
        "alpha is dropped"
    );
    let floats: Vec<f32> = rgb.iter().map(|&v| v as f32 / 255.0).collect();
    assert_eq!(m.observation(Observation::F32(&floats)).unwrap(), chw);
    assert!(
        m.observation(Observation::U8(&rgb[..100]))
            .unwrap_err()
            .to_string()
            .contains("160×160×3")
    );
    let mut bad = floats.clone();
    bad[3] = 2.0;
    assert!(
        m.observation(Observation::F32(&bad))
            .unwrap_err()
            .to_string()
            .contains("index 3")
    );
    // Predicted frames come back as RGBA bytes, one 160×160×4 image per prediction.
    let pred = m.predict_prefixes(&chw, &[0.0, 2.0, 3.0]).unwrap();
    let rgba_out = m.frames_rgba(&pred).unwrap();
    assert_eq!(rgba_out.len(), 3 * h * w * 4);
    assert!(rgba_out.chunks(4).all(|px| px[3] == 255));
    assert_eq!(rgba_out[0], (pred[0] * 255.0).round() as u8);
    let state = model("dpwm", "cpu-small", "cheetah-run", 0);
    assert!(state.observation(Observation::U8(&[1, 2])).is_err());
    assert!(state.frames_rgba(&[0.0; 18]).is_err());
}
