//! Native `Model::predict` against onnxruntime's CPU provider on the same model, one thread each,
//! in alternating rounds of calls in one process, so both see the same phases of a noisy machine (the
//! native half of issue 7's inference peers; `benches/node/onnx.mjs` is the wasm half). Per K =
//! 1, 16, 100, 200, 400 (batch 1): median and min–max ms of each, their ratio, and the largest
//! difference between the two outputs.
//!
//! `cargo bench -p dpwm --bench onnx -- MODEL.safetensors MODEL.onnx [--rounds N]`, where MODEL.onnx
//! is MODEL.safetensors exported by tests/reference/export_onnx.py (`make bench` writes both).
//! onnxruntime is the shared library in npm's `onnxruntime-node` (`benches/node`, installed by
//! `make bench`), or the one `ORT_DYLIB_PATH` names.

use std::path::{Path, PathBuf};
use std::time::Instant;

use burn::tensor::Device;
use dpwm::{ActionSpace, Model};
use ort::session::Session;
use ort::value::Tensor;

/// Untimed, then timed calls per model and round.
const WARM: usize = 20;
const BLOCK: usize = 10;

/// Where `npm install` in benches/node puts onnxruntime-node's CPU library.
const NPM_LIBRARY: &str =
    "benches/node/node_modules/onnxruntime-node/bin/napi-v6/linux/x64/libonnxruntime.so.1";

type Result<T> = std::result::Result<T, Box<dyn std::error::Error>>;

fn main() -> Result<()> {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let rounds = match args.iter().position(|a| a == "--rounds") {
        Some(at) => {
            let n = args.get(at + 1).and_then(|n| n.parse().ok());
            let n = n.ok_or("--rounds needs a whole number")?;
            args.drain(at..at + 2);
            n
        }
        None => 5,
    };
    args.retain(|a| !a.starts_with("--")); // `cargo bench` adds `--bench`
    let [weights, onnx] = args.as_slice() else {
        return Err(
            "usage: cargo bench -p dpwm --bench onnx -- MODEL.safetensors MODEL.onnx".into(),
        );
    };
    // `cargo bench` runs this in crates/dpwm: relative paths are the workspace root's.
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let (weights, onnx) = (root.join(weights), root.join(onnx));
    let library = std::env::var_os("ORT_DYLIB_PATH")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join(NPM_LIBRARY));
    if !library.exists() {
        return Err(format!(
            "no onnxruntime library at {} (cd benches/node && ONNXRUNTIME_NODE_INSTALL=skip npm \
             install, or set ORT_DYLIB_PATH)",
            library.display()
        )
        .into());
    }
    ort::init_from(library.display().to_string()).commit()?;
    let mut session = Session::builder()?
        .with_intra_threads(1)?
        .with_inter_threads(1)?
        .commit_from_file(onnx)?;
    let model = Model::load(&weights, &Device::flex())?;
    let ActionSpace::Continuous { dim: step } = model.config().actions() else {
        return Err("the ONNX export covers state models (continuous actions)".into());
    };
    let obs: Vec<f32> = (0..model.obs_len()).map(|i| (i as f32).cos()).collect();

    println!("| K | dpwm native | onnxruntime (CPU) | dpwm / onnxruntime | max diff |");
    println!("|---:|---:|---:|---:|---:|");
    for k in [1, 16, 100, 200, 400] {
        let actions: Vec<f32> = (0..k * step).map(|i| (i as f32).sin()).collect();
        let mut ort_predict = || -> Result<Vec<f32>> {
            let inputs = ort::inputs![
                "obs" => Tensor::from_array(([1, obs.len()], obs.clone()))?,
                "actions" => Tensor::from_array(([1, k, step], actions.clone()))?,
            ];
            let outputs = session.run(inputs)?;
            Ok(outputs["next"].try_extract_tensor::<f32>()?.1.to_vec())
        };
        let mut ours = || Ok(model.predict(&obs, &[&actions])?);
        let diff = ours()?
            .iter()
            .zip(ort_predict()?)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0f32, f32::max);
        // Rounds of `WARM` untimed calls and `BLOCK` timed ones per model: the two models' 98 MB
        // do not fit in cache together, and one model's weights take tens of calls to settle
        // in it again (as in an application running one model); across rounds both see the same
        // phases of the machine.
        let (mut a, mut b) = (Vec::new(), Vec::new());
        for _ in 0..rounds {
            turn(&mut ours, &mut a)?;
            turn(&mut ort_predict, &mut b)?;
        }
        let (a, b) = (summary(a), summary(b));
        println!(
            "| {k} | {} | {} | {:.2} | {diff:.1e} |",
            a.1,
            b.1,
            a.0 / b.0
        );
    }
    Ok(())
}

/// `f` called `WARM + BLOCK` times, the last `BLOCK` calls timed into `times` (ms).
fn turn(mut f: impl FnMut() -> Result<Vec<f32>>, times: &mut Vec<f64>) -> Result<()> {
    for i in 0..WARM + BLOCK {
        let start = Instant::now();
        f()?;
        if i >= WARM {
            times.push(start.elapsed().as_secs_f64() * 1e3);
        }
    }
    Ok(())
}

/// The median and "median (min–max)" of timings in ms.
fn summary(mut t: Vec<f64>) -> (f64, String) {
    t.sort_by(f64::total_cmp);
    let median = t[t.len() / 2];
    let text = format!("{median:.2} ({:.1}–{:.1})", t[0], t[t.len() - 1]);
    (median, text)
}
