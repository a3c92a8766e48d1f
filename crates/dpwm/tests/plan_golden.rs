//! The planner's decisions over the golden state DPWM (tests/golden/state-dpwm.safetensors) in
//! exact numerics, as `f32` bit patterns in tests/golden/plan.json: the Node test
//! (tests/node/planner.test.mjs) must choose the same actions bit for bit through the npm
//! package. Written when missing (or with `DPWM_BLESS=1`), checked otherwise.

use std::path::Path;

use burn::tensor::Device;
use dpwm::{Model, Numerics, PlanSettings, Planner};

fn settings() -> PlanSettings {
    PlanSettings {
        samples: 16,
        iterations: 2,
        horizon: 8,
        elites: 4,
        stride: 2,
        seed: 5,
        ..Default::default()
    }
}

#[test]
fn decisions_match_the_golden_file() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/golden");
    let mut model = Model::load(&dir.join("state-dpwm.safetensors"), &Device::flex()).unwrap();
    model.set_numerics(Numerics::Exact).unwrap();
    let state: Vec<f32> = (0..18).map(|i| 0.3 * ((i as f32) * 0.7).sin()).collect();
    let mut planner = Planner::new(&model, settings()).unwrap();
    let bits: Vec<Vec<u32>> = (0..3)
        .map(|_| {
            let d = planner.decide(&model, &state).unwrap();
            d.actions.iter().map(|a| a.to_bits()).collect()
        })
        .collect();
    let path = dir.join("plan.json");
    if std::env::var_os("DPWM_BLESS").is_some() || !path.exists() {
        let golden = serde_json::json!({
            "model": "state-dpwm", "settings": settings(), "state": state, "decisions": bits,
        });
        std::fs::write(&path, serde_json::to_string_pretty(&golden).unwrap() + "\n").unwrap();
        return;
    }
    let golden: serde_json::Value = serde_json::from_slice(&std::fs::read(&path).unwrap()).unwrap();
    let want: Vec<Vec<u32>> = serde_json::from_value(golden["decisions"].clone()).unwrap();
    assert_eq!(
        bits, want,
        "the planner's decisions changed (DPWM_BLESS=1 rewrites them)"
    );
}
