//! Cross-target golden fixtures (`tests/golden/`, format in `tests/fixtures.rs`): small seeded
//! models, fixed inputs and the native outputs, which the wasm test and the Node test must
//! reproduce. Missing fixtures are written; `DPWM_BLESS=1` rewrites them all. Existing ones are
//! checked: the seeded weights must regenerate byte for byte, and the outputs must agree; in
//! exact mode (`NAME.exact.safetensors`) bit for bit, on any x86-64 (`make test-exact` runs this
//! test again on emulated CPUs without AVX-512 or FMA).

#[path = "../../../tests/fixtures.rs"]
mod fixtures;

use std::path::{Path, PathBuf};

use burn::tensor::Device;
use dpwm::rng::Rng;
use dpwm::{Model, ModelConfig, Normalizer, Numerics, ObsSpace};
use fixtures::{Io, NAMES, Values, inputs, run};

fn dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/golden")
}

/// The fixture model `name`, freshly initialized from its seed, with a non-trivial normalizer.
fn build(name: &str) -> Model {
    let (kind, env) = match name {
        "state-dpwm" | "recipe-dpwm" => ("dpwm", "cheetah-run"),
        "pixel-dpwm" | "two-frame-dpwm" | "skip-dpwm" | "recipe-pixel-dpwm" | "ball-dpwm"
        | "track-dpwm" => ("dpwm", "pong"),
        "adm" => ("adm", "cheetah-run"),
        "one-step" => ("one_step", "cheetah-run"),
        "mosim" => ("mosim", "humanoid-walk"),
        other => panic!("unknown fixture {other}"),
    };
    // The recipe's fixtures: its options (residual gate for states, horizon code, last token,
    // causal window, no dropout) at the fixtures' small sizes; the pixel one as the demo's model
    // (two frames, skip path).
    let ball = matches!(name, "ball-dpwm" | "track-dpwm");
    let preset = match name.starts_with("recipe") || ball {
        true => "cpu-recipe",
        false => "cpu-small",
    };
    let mut config = ModelConfig::preset(kind, preset, env).unwrap();
    match &mut config {
        ModelConfig::Dpwm(c) => {
            c.latent = 32;
            c.state_encoder.width = 32;
            c.pixel_codec.channels = vec![8; 5];
            c.pixel_codec.groups = 4;
            c.action_encoder.d_model = 32;
            c.dynamics.hidden = 64;
            c.dynamics.blocks = 2;
            let demo = ball || matches!(name, "skip-dpwm" | "recipe-pixel-dpwm");
            c.frames = if demo || name == "two-frame-dpwm" {
                2
            } else {
                1
            };
            c.skip = if demo { 3 } else { 0 };
            c.ball = ball;
            c.ball_track = name == "track-dpwm";
        }
        ModelConfig::Adm(c) => c.hidden = 32,
        ModelConfig::OneStep(c) => c.width = 32,
        ModelConfig::Mosim(_) => {}
    }
    let seed = NAMES.iter().position(|n| *n == name).unwrap() as u64;
    let normalizer = match config.obs() {
        ObsSpace::State { dim } => {
            let mut rng = Rng::new(100 + seed);
            Some(Normalizer {
                mean: (0..dim).map(|_| rng.normal() as f32).collect(),
                std: (0..dim).map(|_| 0.5 + rng.uniform() as f32).collect(),
            })
        }
        ObsSpace::Pixels { .. } => None,
    };
    if let (ModelConfig::Mosim(c), Some(n)) = (&mut config, &normalizer) {
        (c.state_mean, c.state_std) = (n.mean.clone(), n.std.clone());
    }
    let mut model = Model::new(config, env, seed, &Device::flex()).unwrap();
    model.meta.normalizer = normalizer;
    model.meta.provenance.k_max = 100;
    model
}

/// Every output of `got` against `golden` (another x86 CPU may pick another gemm kernel, AVX2
/// or AVX-512, which changes rounding): the largest scaled difference, and bytes flipped.
fn compare(fixture: &str, golden: &Io, got: &Io, plane: usize) -> (f32, usize) {
    let (mut worst, mut flips) = (0.0f32, 0);
    for (name, want) in golden {
        let Some((kind, key)) = name.split_once('.').filter(|(k, _)| *k != "actions") else {
            continue;
        };
        match (want, &got[name]) {
            (Values::F32(a), Values::F32(b)) => {
                let d = fixtures::scaled_diff(a, b);
                let tol = fixtures::tolerance(fixture, fixtures::steps(golden, key));
                assert!(d <= tol, "{fixture} {name}: moved by {d:e} > {tol:e}");
                worst = worst.max(d);
            }
            (Values::U8(a), Values::U8(b)) => {
                let chw = golden[&format!("pred.{key}")].f32();
                let n = fixtures::frame_flips(chw, a, b, plane);
                flips += n.unwrap_or_else(|e| panic!("{fixture} {kind}.{key}: {e}"));
            }
            _ => panic!("{name}: dtype changed"),
        }
    }
    (worst, flips)
}

#[test]
fn golden_fixtures_match_native_outputs() {
    let bless = std::env::var_os("DPWM_BLESS").is_some();
    std::fs::create_dir_all(dir()).unwrap();
    for (seed, name) in NAMES.iter().enumerate() {
        let weights_path = dir().join(format!("{name}.safetensors"));
        let io_path = dir().join(format!("{name}.io.safetensors"));
        let model = build(name);
        let bytes = model.to_bytes().unwrap();
        if bless || !weights_path.exists() || !io_path.exists() {
            let mut io = inputs(&model, seed as u64);
            run(&model, &mut io);
            model.save(&weights_path).unwrap();
            write_atomic(&io_path, &fixtures::serialize(&io));
            eprintln!("{name}: wrote fixture ({} weight bytes)", bytes.len());
            continue;
        }
        let stored = std::fs::read(&weights_path).unwrap();
        assert!(
            stored == bytes,
            "{name}: seeded weights no longer regenerate"
        );
        let golden = fixtures::parse(&std::fs::read(&io_path).unwrap());
        let model = Model::from_bytes(&stored, &Device::flex()).unwrap();
        let mut got: Io = golden
            .iter()
            .filter(|(n, _)| *n == "obs" || n.starts_with("actions."))
            .map(|(n, v)| (n.clone(), v.clone()))
            .collect();
        run(&model, &mut got);
        let plane = match model.config().obs() {
            ObsSpace::Pixels { height, width, .. } => height * width,
            ObsSpace::State { .. } => 0,
        };
        let (worst, flips) = compare(name, &golden, &got, plane);
        eprintln!(
            "{name}: max scaled |Δ| {worst:e}, frame bytes flipped at a rounding edge {flips}"
        );
    }
}

/// In exact mode every output of every fixture has the stored bits. Missing files are written
/// (`DPWM_BLESS=1` rewrites them).
#[test]
fn exact_fixtures_are_bit_identical() {
    let bless = std::env::var_os("DPWM_BLESS").is_some();
    for name in NAMES {
        let weights = std::fs::read(dir().join(format!("{name}.safetensors"))).unwrap();
        let inputs =
            fixtures::parse(&std::fs::read(dir().join(format!("{name}.io.safetensors"))).unwrap());
        let mut model = Model::from_bytes(&weights, &Device::flex()).unwrap();
        model.set_numerics(Numerics::Exact).unwrap();
        let mut io: Io = inputs
            .iter()
            .filter(|(n, _)| *n == "obs" || n.starts_with("actions."))
            .map(|(n, v)| (n.clone(), v.clone()))
            .collect();
        run(&model, &mut io);
        let got = fixtures::outputs(&io);
        let path = dir().join(format!("{name}.exact.safetensors"));
        if bless || !path.exists() {
            write_atomic(&path, &fixtures::serialize(&got));
            eprintln!("{name}: wrote exact outputs");
            continue;
        }
        let want = fixtures::parse(&std::fs::read(&path).unwrap());
        if let Some(diff) = fixtures::first_bit_difference(&want, &got) {
            panic!("{name} in exact mode: {diff}");
        }
        let fast = fixtures::outputs(&inputs);
        let worst = (fast.iter())
            .filter_map(|(n, v)| match v {
                Values::F32(v) => Some(fixtures::scaled_diff(v, got[n].f32())),
                Values::U8(_) => None,
            })
            .fold(0.0, f32::max);
        eprintln!(
            "{name}: exact outputs bit-identical; max scaled |exact − stored fast| {worst:e}"
        );
    }
}

/// In exact mode a prediction has the same bits alone or in a batch of other horizons (what lets
/// the page, one sequence per call, reproduce `dpwm episode`, 16 per call).
#[test]
fn exact_predictions_do_not_depend_on_the_batch() {
    for name in NAMES {
        let weights = std::fs::read(dir().join(format!("{name}.safetensors"))).unwrap();
        let io =
            fixtures::parse(&std::fs::read(dir().join(format!("{name}.io.safetensors"))).unwrap());
        let mut model = Model::from_bytes(&weights, &Device::flex()).unwrap();
        model.set_numerics(Numerics::Exact).unwrap();
        let obs = match &io["obs"] {
            Values::F32(v) => model.observation(dpwm::Observation::F32(v)),
            Values::U8(v) => model.observation(dpwm::Observation::U8(v)),
        }
        .unwrap();
        let seqs: Vec<&[f32]> = (fixtures::HORIZONS.iter())
            .map(|k| io[&format!("actions.K{k}")].f32())
            .collect();
        let n = seqs.len();
        let batch = model.predict(&obs.repeat(n), &seqs).unwrap();
        let alone: Vec<f32> = (seqs.iter())
            .flat_map(|a| model.predict(&obs, &[a]).unwrap())
            .collect();
        let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert!(
            bits(&batch) == bits(&alone),
            "{name}: a batch changes the bits"
        );
    }
}

fn write_atomic(path: &Path, bytes: &[u8]) {
    let tmp = path.with_extension("tmp");
    std::fs::write(&tmp, bytes).unwrap();
    std::fs::rename(tmp, path).unwrap();
}
