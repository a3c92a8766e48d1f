//! A mutation fuzzer on stable Rust (docs/reliability.md): valid weights files of every model
//! kind, real datasets (npz episodes and meta.json) and the committed TOML configs, mutated
//! (bit flips, extreme bytes and integers, truncation, insertion, deletion, and JSON / TOML
//! fields set to extreme values), each given to its loader. Every case must load or give a
//! named error, allocate at most `CASE_BYTES` beyond what it was given and take at most
//! `CASE_SECONDS`; a loaded model must predict finite values or refuse by name.
//!
//! `DPWM_FUZZ_CASES` (default 100 000) and `DPWM_FUZZ_SEED` (default 0) set the run; case `i`
//! of seed `s` is reproduced by the same pair. The counts are printed (`--nocapture`).

use std::alloc::{GlobalAlloc, Layout, System};
use std::collections::BTreeMap;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering::Relaxed};
use std::time::Instant;

use burn::tensor::Device;
use dpwm::rng::Rng;
use dpwm::{Model, ModelConfig, Network};
use dpwm_trainer::config::RunConfig;
use dpwm_trainer::data::Dataset;
use serde_json::Value;

mod common;
use common::{collect_pong, collect_random, tmp};

/// Counts the bytes live and their peak, to bound what one case allocates.
struct Counting;
static LIVE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let now = LIVE.fetch_add(layout.size(), Relaxed) + layout.size();
        PEAK.fetch_max(now, Relaxed);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        LIVE.fetch_sub(layout.size(), Relaxed);
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

const CASE_BYTES: usize = 64 << 20;
const CASE_SECONDS: f64 = 2.0;

/// Values that break parsers and size computations.
const EXTREME: [f64; 12] = [
    0.0,
    -1.0,
    1.0,
    2.0,
    255.0,
    65_536.0,
    2_147_483_648.0,
    4_294_967_296.0,
    9.007e15,
    1.8e19,
    1e30,
    1e-30,
];

fn extreme(rng: &mut Rng) -> f64 {
    EXTREME[rng.range(0, EXTREME.len() - 1)] * if rng.uniform() < 0.2 { -1.0 } else { 1.0 }
}

/// One random byte-level mutation of `b`.
fn mutate_bytes(rng: &mut Rng, b: &mut Vec<u8>) {
    let at = |rng: &mut Rng, b: &Vec<u8>| rng.range(0, b.len().max(1) - 1);
    match rng.range(0, 5) {
        0 => {
            for _ in 0..rng.range(1, 8) {
                let i = at(rng, b);
                if let Some(x) = b.get_mut(i) {
                    *x ^= 1 << rng.range(0, 7);
                }
            }
        }
        1 => {
            let i = at(rng, b);
            if let Some(x) = b.get_mut(i) {
                *x = [0, 0xff, 0x7f, 0x80][rng.range(0, 3)];
            }
        }
        2 => b.truncate(at(rng, b)),
        3 => {
            let i = at(rng, b).min(b.len());
            let junk: Vec<u8> = (0..rng.range(1, 64))
                .map(|_| rng.range(0, 255) as u8)
                .collect();
            b.splice(i..i, junk);
        }
        4 => {
            let i = at(rng, b).min(b.len());
            let end = (i + rng.range(1, 256)).min(b.len());
            b.drain(i..end);
        }
        _ => {
            let i = at(rng, b);
            let v = (extreme(rng).abs() as u64).to_le_bytes();
            let end = (i + 8).min(b.len());
            b[i..end].copy_from_slice(&v[..end - i]);
        }
    }
}

/// Sets one random leaf of `v` to an extreme or ill-typed value.
fn mutate_json(rng: &mut Rng, v: &mut Value) {
    let mut leaves = vec![];
    fn walk<'a>(v: &'a mut Value, out: &mut Vec<&'a mut Value>) {
        match v {
            Value::Object(m) => m.values_mut().for_each(|x| walk(x, out)),
            Value::Array(a) => a.iter_mut().for_each(|x| walk(x, out)),
            leaf => out.push(leaf),
        }
    }
    walk(v, &mut leaves);
    if leaves.is_empty() {
        return;
    }
    let i = rng.range(0, leaves.len() - 1);
    *leaves.swap_remove(i) = match rng.range(0, 6) {
        0 => Value::Null,
        1 => Value::String("x".repeat(rng.range(0, 300))),
        2 => serde_json::json!([1, [2], {"a": 3}]),
        3 => Value::from(u64::MAX),
        _ => serde_json::Number::from_f64(extreme(rng))
            .map(|n| match n.as_f64() {
                Some(f) if f.fract() == 0.0 && f.abs() < 9e15 => Value::from(f as i64),
                _ => Value::Number(n),
            })
            .unwrap_or(Value::Null),
    };
}

/// A safetensors file with its `dpwm` metadata or its tensor header mutated as JSON.
fn mutate_safetensors(rng: &mut Rng, b: &[u8]) -> Vec<u8> {
    let n = u64::from_le_bytes(b[..8].try_into().unwrap()) as usize;
    let mut header: Value = serde_json::from_slice(&b[8..8 + n]).unwrap();
    if rng.uniform() < 0.6 {
        let meta = &mut header["__metadata__"]["dpwm"];
        let mut inner: Value = serde_json::from_str(meta.as_str().unwrap()).unwrap();
        mutate_json(rng, &mut inner);
        *meta = Value::String(inner.to_string());
    } else {
        mutate_json(rng, &mut header);
    }
    let head = header.to_string().into_bytes();
    let mut out = (head.len() as u64).to_le_bytes().to_vec();
    out.extend(head);
    out.extend(&b[8 + n..]);
    out
}

/// Tiny valid models of every kind (and a pixel DPWM on 32×32 frames): fast cases.
fn seed_models(device: &Device) -> Vec<Vec<u8>> {
    let mut files = vec![];
    for (kind, env) in [
        ("dpwm", "cheetah-run"),
        ("one_step", "cheetah-run"),
        ("adm", "cheetah-run"),
        ("mosim", "humanoid-walk"),
        ("dpwm", "pong"),
    ] {
        let mut c = ModelConfig::preset(kind, "cpu-small", env).unwrap();
        match &mut c {
            ModelConfig::Dpwm(d) => {
                (
                    d.latent,
                    d.state_encoder.width,
                    d.dynamics.hidden,
                    d.dynamics.blocks,
                ) = (8, 8, 8, 1);
                (
                    d.action_encoder.d_model,
                    d.action_encoder.heads,
                    d.action_encoder.layers,
                ) = (8, 2, 1);
                d.pixel_codec.channels = vec![8, 8];
                if let dpwm::ObsSpace::Pixels { height, width, .. } = &mut d.obs {
                    (*height, *width) = (32, 32);
                }
            }
            ModelConfig::OneStep(o) => (o.width, o.layers) = (8, 1),
            ModelConfig::Adm(a) => (a.hidden, a.gru_layers, a.res_blocks) = (8, 1, 1),
            ModelConfig::Mosim(m) => {
                for net in [&mut m.m_net, &mut m.b_net, &mut m.a_net, &mut m.c_net] {
                    (net.blocks, net.width) = (1, 8);
                }
            }
        }
        files.push(Model::new(c, env, 1, device).unwrap().to_bytes().unwrap());
    }
    files
}

/// Loads `bytes`; a model that loads predicts from ordinary inputs.
fn weights_case(bytes: &[u8], device: &Device) -> Result<&'static str, String> {
    let m = Model::from_bytes(bytes, device).map_err(|e| e.to_string())?;
    let obs = vec![0.5; m.obs_len()];
    let steps = m.config().actions().step_len();
    let pred = m
        .predict(&obs, &[&vec![1.0; steps * 3]])
        .map_err(|e| e.to_string())?;
    match pred.iter().all(|v| v.is_finite()) {
        true => Ok("weights: loaded and predicted"),
        false => panic!("a loaded model predicted a non-finite value"),
    }
}

/// Writes `files` (name, bytes) into `dir` and loads the dataset there.
fn dataset_case(dir: &Path, files: &[(String, Vec<u8>)]) -> Result<&'static str, String> {
    let _ = std::fs::remove_dir_all(dir);
    for (name, bytes) in files {
        let path = dir.join(name);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(path, bytes).unwrap();
    }
    Dataset::load(dir)
        .map(|_| "dataset: loaded")
        .map_err(|e| format!("{e:#}"))
}

/// Parses a config and counts the parameters of the model it asks for on `data`.
fn config_case(text: &str, data: &Dataset, device: &Device) -> Result<&'static str, String> {
    let c = RunConfig::parse(text).map_err(|e| format!("{e:#}"))?;
    let model = c.model_config(data).map_err(|e| format!("{e:#}"))?;
    Network::parameters(&model, device).map_err(|e| e.to_string())?;
    Ok("config: parsed and sized")
}

fn files_of(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut out = vec![];
    for sub in ["", "train", "eval"] {
        for e in std::fs::read_dir(dir.join(sub)).unwrap().flatten() {
            if e.path().is_file() {
                let name = Path::new(sub).join(e.file_name());
                out.push((
                    name.to_string_lossy().to_string(),
                    std::fs::read(e.path()).unwrap(),
                ));
            }
        }
    }
    out.sort();
    out
}

fn configs() -> Vec<String> {
    let mut stack = vec![PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("configs")];
    let mut out = vec![];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(d).unwrap().flatten() {
            match e.path().extension().is_some_and(|x| x == "toml") {
                true => out.push(std::fs::read_to_string(e.path()).unwrap()),
                false if e.path().is_dir() => stack.push(e.path()),
                false => {}
            }
        }
    }
    out.sort();
    out
}

#[test]
fn mutated_inputs_load_or_give_a_named_error_within_bounds() {
    let env = |k: &str, d: u64| {
        std::env::var(k)
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(d)
    };
    let (cases, seed) = (env("DPWM_FUZZ_CASES", 100_000), env("DPWM_FUZZ_SEED", 0));
    let device = Device::flex();
    let root = tmp("fuzz");
    let (walker, pong) = (root.join("walker"), root.join("pong"));
    collect_random("walker-run", 1, 1, 12, &walker);
    collect_pong(1, 1, 4, &pong);
    let datasets = [files_of(&walker), files_of(&pong)];
    let state_data = Dataset::load(&walker).unwrap();
    let (models, configs) = (seed_models(&device), configs());
    let case_dir = root.join("case");
    let mut counts: BTreeMap<String, u64> = BTreeMap::new();
    let mut time: BTreeMap<&str, f64> = BTreeMap::new();
    let clock = Instant::now();
    for i in 0..cases {
        let mut rng = Rng::new(seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ i);
        let base = LIVE.load(Relaxed);
        PEAK.store(base, Relaxed);
        let start = Instant::now();
        let kind = ["weights", "weights", "dataset", "config"][rng.range(0, 3)];
        let outcome = catch_unwind(AssertUnwindSafe(|| match kind {
            "weights" => {
                let seedfile = &models[rng.range(0, models.len() - 1)];
                let mut b = match rng.uniform() < 0.5 {
                    true => mutate_safetensors(&mut rng, seedfile),
                    false => seedfile.clone(),
                };
                for _ in 0..rng.range(0, 2) {
                    mutate_bytes(&mut rng, &mut b);
                }
                weights_case(&b, &device)
            }
            "dataset" => {
                let mut files = datasets[rng.range(0, 1)].clone();
                let f = rng.range(0, files.len() - 1);
                let (name, bytes) = &mut files[f];
                match name == "meta.json" && rng.uniform() < 0.7 {
                    true => {
                        let mut v: Value = serde_json::from_slice(bytes).unwrap();
                        mutate_json(&mut rng, &mut v);
                        *bytes = v.to_string().into_bytes();
                    }
                    false => mutate_bytes(&mut rng, bytes),
                }
                dataset_case(&case_dir, &files)
            }
            _ => {
                let mut text = configs[rng.range(0, configs.len() - 1)].clone();
                match rng.uniform() < 0.7 {
                    true => {
                        let mut v: Value = toml::from_str::<toml::Value>(&text)
                            .map(|t| serde_json::to_value(t).unwrap())
                            .unwrap();
                        mutate_json(&mut rng, &mut v);
                        text = toml::to_string(&v).unwrap_or(text);
                    }
                    false => {
                        let mut b = text.into_bytes();
                        mutate_bytes(&mut rng, &mut b);
                        text = String::from_utf8_lossy(&b).to_string();
                    }
                }
                config_case(&text, &state_data, &device)
            }
        }));
        let (seconds, bytes) = (start.elapsed().as_secs_f64(), PEAK.load(Relaxed) - base);
        let label = match outcome {
            Err(_) => panic!("case {i} (seed {seed}) panicked"),
            Ok(Ok(what)) => what.to_string(),
            Ok(Err(message)) => {
                assert!(
                    !message.trim().is_empty(),
                    "case {i} (seed {seed}): an empty error"
                );
                // The kind of error: without paths, numbers and quoted names, at most 60 chars.
                let dir = case_dir.display().to_string();
                let text = message
                    .replace(&dir, "")
                    .replace(|c: char| c.is_ascii_digit(), "");
                let text: String = text.split('\'').step_by(2).collect::<Vec<_>>().join("'…'");
                format!(
                    "{kind} refused: {}",
                    text.chars().take(60).collect::<String>()
                )
            }
        };
        assert!(
            seconds <= CASE_SECONDS,
            "case {i} (seed {seed}) took {seconds:.2} s: {label}"
        );
        assert!(
            bytes <= CASE_BYTES,
            "case {i} (seed {seed}) allocated {bytes} bytes: {label}"
        );
        *counts.entry(label).or_default() += 1;
        *time.entry(kind).or_default() += seconds;
        if (i + 1) % 250_000 == 0 {
            let rate = (i + 1) as f64 / clock.elapsed().as_secs_f64();
            let eta = (cases - i - 1) as f64 / rate;
            eprintln!("fuzz: {}/{cases} cases, {rate:.0}/s, ETA {eta:.0} s", i + 1);
        }
    }
    let seconds = clock.elapsed().as_secs_f64();
    println!(
        "fuzz: {cases} cases (seed {seed}) in {seconds:.1} s ({:.0}/s), outcomes:",
        cases as f64 / seconds
    );
    for (label, n) in &counts {
        println!("{n:>10}  {label}");
    }
    println!("seconds per kind: {time:?}");
    let _ = std::fs::remove_dir_all(root);
}
