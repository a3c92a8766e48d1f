//! The native golden fixtures (`tests/golden/`), recomputed in wasm: once through the Rust API
//! (float outputs) and once through the JS API (`WorldModel`, as `pkg/` exports it): in fast
//! mode within the tolerances of `tests/fixtures.rs`; in exact mode (the package's default) both
//! must give the native exact outputs' bits.
//! Run with `wasm-pack test --node --release crates/dpwm-wasm`.
#![cfg(target_arch = "wasm32")]

#[path = "../../../tests/fixtures.rs"]
mod fixtures;

use burn::tensor::Device;
use dpwm::{Model, Numerics, ObsSpace, Observation};
use dpwm_wasm::WorldModel;
use fixtures::{HORIZONS, Io, Values, frame_flips, run, scaled_diff, steps, tolerance};
use js_sys::{Float32Array, Uint8Array, Uint8ClampedArray};
use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_test::{console_log, wasm_bindgen_test};

macro_rules! fixture {
    ($name:literal) => {
        (
            $name,
            include_bytes!(concat!("../../../tests/golden/", $name, ".safetensors")),
            include_bytes!(concat!("../../../tests/golden/", $name, ".io.safetensors")),
            include_bytes!(concat!(
                "../../../tests/golden/",
                $name,
                ".exact.safetensors"
            )),
        )
    };
}

/// A fixture's name and its three files: weights, inputs and fast outputs, exact outputs.
type Fixture = (&'static str, &'static [u8], &'static [u8], &'static [u8]);

const FIXTURES: [Fixture; 11] = [
    fixture!("state-dpwm"),
    fixture!("pixel-dpwm"),
    fixture!("adm"),
    fixture!("one-step"),
    fixture!("mosim"),
    fixture!("two-frame-dpwm"),
    fixture!("skip-dpwm"),
    fixture!("recipe-dpwm"),
    fixture!("recipe-pixel-dpwm"),
    fixture!("ball-dpwm"),
    fixture!("track-dpwm"),
];

/// The fixture's inputs as the JS API takes them.
fn js_inputs(io: &Io, model: &Model, actions: &str) -> (JsValue, JsValue) {
    let obs: JsValue = match &io["obs"] {
        Values::F32(v) => Float32Array::from(v.as_slice()).into(),
        Values::U8(v) => Uint8Array::from(v.as_slice()).into(),
    };
    let a = io[actions].f32();
    let actions: JsValue = match model.config().actions() {
        dpwm::ActionSpace::Continuous { .. } => Float32Array::from(a).into(),
        dpwm::ActionSpace::Discrete { .. } => {
            let bytes: Vec<u8> = a.iter().map(|&x| x as u8).collect();
            Uint8Array::from(bytes.as_slice()).into()
        }
    };
    (obs, actions)
}

/// A JS API output, as floats (states) or bytes (frames).
fn js_output(v: JsValue) -> Values {
    if let Some(a) = v.dyn_ref::<Float32Array>() {
        Values::F32(a.to_vec())
    } else {
        Values::U8(v.dyn_into::<Uint8ClampedArray>().unwrap().to_vec())
    }
}

#[wasm_bindgen_test]
fn golden_fixtures_match_native_in_wasm() {
    for (name, weights, io, _) in FIXTURES {
        let io = fixtures::parse(io);
        let model = Model::from_bytes(weights, &Device::flex()).unwrap();
        let mut api = WorldModel::from_bytes(js_sys::Uint8Array::from(weights).into())
            .map_err(JsValue::from)
            .unwrap();
        api.set_numerics("fast".into())
            .map_err(JsValue::from)
            .unwrap();
        let obs = match &io["obs"] {
            Values::F32(v) => model.observation(Observation::F32(v)),
            Values::U8(v) => model.observation(Observation::U8(v)),
        }
        .unwrap();
        let plane = match model.config().obs() {
            ObsSpace::Pixels { height, width, .. } => height * width,
            ObsSpace::State { .. } => 0,
        };
        let flips = |name: &str, v: &[u8]| {
            let (chw, rgba) = (
                io[&format!("pred.{name}")].f32(),
                io[&format!("rgba.{name}")].u8(),
            );
            frame_flips(chw, rgba, v, plane).unwrap_or_else(|e| panic!("{name}: {e}"))
        };
        let (mut worst, mut bytes) = (0.0f32, 0);
        for k in HORIZONS {
            let actions = format!("actions.K{k}");
            // The Rust API in wasm: float outputs.
            let pred = model.predict(&obs, &[io[&actions].f32()]).unwrap();
            // Agreement rules (`tests/fixtures.rs`, `docs/numerics.md`): floats within
            // `tolerance`, quantized frames equal up to rounding-edge flips.
            let d = scaled_diff(io[&format!("pred.K{k}")].f32(), &pred);
            assert!(
                d <= tolerance(name, k),
                "{name} K={k}: wasm differs by {d:e}"
            );
            worst = worst.max(d);
            // The JS API: what `pkg/` returns.
            let (o, a) = js_inputs(&io, &model, &actions);
            let out = js_output(api.predict(o, a).map_err(JsValue::from).unwrap());
            match &out {
                Values::F32(v) => assert_eq!(v, &pred, "{name} K={k}: JS API ≠ Rust API"),
                Values::U8(v) => bytes += flips(&format!("K{k}"), v),
            }
            console_log!("{name} K={k}: max scaled |Δ| vs native {d:e}");
        }
        let (o, a) = js_inputs(&io, &model, "actions.prefix");
        let prefixes = api.predict_prefixes(o, a).map_err(JsValue::from).unwrap();
        match js_output(prefixes) {
            Values::F32(v) => {
                let d = scaled_diff(io["pred.prefix"].f32(), &v);
                assert!(
                    d <= tolerance(name, steps(&io, "prefix")),
                    "{name} prefixes: {d:e}"
                );
                worst = worst.max(d);
            }
            Values::U8(v) => bytes += flips("prefix", &v),
        }
        console_log!(
            "{name}: max scaled |Δ| {worst:e}, frame bytes flipped at a rounding edge {bytes}"
        );
    }
}

#[wasm_bindgen_test]
fn exact_fixtures_are_bit_identical_in_wasm() {
    for (name, weights, io, exact) in FIXTURES {
        let (io, want) = (fixtures::parse(io), fixtures::parse(exact));
        // The Rust API.
        let mut model = Model::from_bytes(weights, &Device::flex()).unwrap();
        model.set_numerics(Numerics::Exact).unwrap();
        let mut got: Io = (io.iter())
            .filter(|(n, _)| *n == "obs" || n.starts_with("actions."))
            .map(|(n, v)| (n.clone(), v.clone()))
            .collect();
        run(&model, &mut got);
        if let Some(diff) = fixtures::first_bit_difference(&want, &fixtures::outputs(&got)) {
            panic!("{name} in exact mode, Rust API in wasm: {diff}");
        }
        // The JS API: states as floats, frames as the RGBA bytes.
        let api = WorldModel::from_bytes(js_sys::Uint8Array::from(weights).into())
            .map_err(JsValue::from)
            .unwrap();
        assert_eq!(
            api.numerics(),
            "exact",
            "the package predicts exactly by default"
        );
        let key = |kind: &str, out: &Values| match out {
            Values::F32(_) => format!("pred.{kind}"),
            Values::U8(_) => format!("rgba.{kind}"),
        };
        let mut js = Io::new();
        for k in HORIZONS {
            let (o, a) = js_inputs(&io, &model, &format!("actions.K{k}"));
            let out = js_output(api.predict(o, a).map_err(JsValue::from).unwrap());
            js.insert(key(&format!("K{k}"), &out), out);
        }
        let (o, a) = js_inputs(&io, &model, "actions.prefix");
        let out = js_output(api.predict_prefixes(o, a).map_err(JsValue::from).unwrap());
        js.insert(key("prefix", &out), out);
        let want: Io = (want.into_iter())
            .filter(|(n, _)| js.contains_key(n))
            .collect();
        assert_eq!(
            want.len(),
            js.len(),
            "{name}: every JS output has its exact golden"
        );
        if let Some(diff) = fixtures::first_bit_difference(&want, &js) {
            panic!("{name} in exact mode, JS API: {diff}");
        }
        console_log!("{name}: exact mode bit-identical to native (Rust and JS API)");
    }
}
