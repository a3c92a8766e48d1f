//! The collectors run for real (small sizes) and the loader reads, checks and samples them.

use std::path::Path;
use std::process::Command;

use dpwm::rng::Rng;
use dpwm::{ActionSpace, ObsSpace};
use dpwm_trainer::data::{Dataset, Frames};
use dpwm_trainer::python;
use dpwm_trainer::windows::{HorizonDist, batch, eval_windows, sample_k, sample_window};

mod common;
use common::{collect, collect_pong, collect_random, tmp};

fn py(code: &str) -> String {
    let out = Command::new(python::interpreter())
        .arg("-c")
        .arg(code)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

#[test]
fn dmc_collect_load_and_sample() {
    for (task, dim, adim) in [
        ("cheetah-run", 18, 6),
        ("humanoid-walk", 55, 21),
        ("hopper-hop", 14, 4),
        ("walker-run", 18, 6),
    ] {
        let out = tmp(task);
        collect_random(task, 2, 1, 60, &out);
        let data = Dataset::load(&out).unwrap();
        assert_eq!(data.obs_space, ObsSpace::State { dim }, "{task}");
        assert_eq!(data.action_space, ActionSpace::Continuous { dim: adim });
        assert_eq!(
            (data.train.len(), data.eval.len(), data.train[0].steps),
            (2, 1, 60)
        );
        let norm = data.normalizer().unwrap().unwrap();
        assert_eq!(norm.dim(), dim);
        // A sampled window's endpoint is the observation K steps later in the episode file, as
        // numpy reads it.
        let mut rng = Rng::new(1);
        let w = sample_window(&mut rng, &data.train, 25).unwrap();
        let b = batch(
            &data.train,
            &[w],
            (data.obs_space, 1),
            data.action_space,
            &burn::tensor::Device::flex(),
        );
        let target = b.target.into_data().try_to_vec::<f32>().unwrap();
        let file = out.join(&data.meta.splits.train[w.episode].file);
        let numpy = py(&format!(
            "import numpy as np; print(' '.join(repr(float(x)) for x in np.load('{}')['obs'][{}]))",
            file.display(),
            w.start + 25
        ));
        let numpy: Vec<f32> = numpy
            .split_whitespace()
            .map(|x| x.parse().unwrap())
            .collect();
        assert_eq!(target, numpy, "{task}");
        std::fs::remove_dir_all(out).unwrap();
    }
}

#[test]
fn same_seed_same_files() {
    let (a, b) = (tmp("seed-a"), tmp("seed-b"));
    for out in [&a, &b] {
        collect(
            &[
                "dmc",
                "--task",
                "hopper-hop",
                "--policy",
                "ou",
                "--episodes",
                "1",
                "--eval-episodes",
                "1",
                "--max-steps",
                "80",
                "--seed",
                "3",
            ],
            out,
        );
    }
    // Collecting took another time (meta.json's `collection`): one identity still.
    let meta = std::fs::read_to_string(b.join("meta.json")).unwrap();
    let mut meta: serde_json::Value = serde_json::from_str(&meta).unwrap();
    meta["collection"]["seconds"] = 12345.0.into();
    std::fs::write(b.join("meta.json"), meta.to_string()).unwrap();
    let (da, db) = (Dataset::load(&a).unwrap(), Dataset::load(&b).unwrap());
    assert_eq!(da.hash, db.hash);
    let shas = |d: &Dataset| {
        d.meta
            .splits
            .train
            .iter()
            .chain(&d.meta.splits.eval)
            .map(|e| e.sha256.clone())
            .collect::<Vec<_>>()
    };
    assert_eq!(shas(&da), shas(&db));
    let Frames::F32(obs) = &da.train[0].obs else {
        panic!()
    };
    assert!(obs.iter().any(|&v| v != obs[0]), "the episode moves");
    for d in [a, b] {
        std::fs::remove_dir_all(d).unwrap();
    }
}

#[test]
fn pong_collect_and_load() {
    let out = tmp("pong");
    collect_pong(1, 1, 40, &out);
    let data = Dataset::load(&out).unwrap();
    assert_eq!(
        data.obs_space,
        ObsSpace::Pixels {
            channels: 3,
            height: 160,
            width: 160
        }
    );
    assert_eq!(data.action_space, ActionSpace::Discrete { n: 4 });
    let Frames::U8(frames) = &data.train[0].obs else {
        panic!("frames are u8")
    };
    assert_eq!(frames.len(), 41 * 160 * 160 * 3);
    let windows = eval_windows(&data.eval, &[1, 16], 4, 0);
    assert_eq!(
        windows,
        eval_windows(&data.eval, &[1, 16], 4, 0),
        "evaluation windows are fixed"
    );
    let b = batch(
        &data.eval,
        &windows[1].1,
        (data.obs_space, 1),
        data.action_space,
        &burn::tensor::Device::flex(),
    );
    assert_eq!(b.obs.dims(), [4, 3 * 160 * 160]);
    std::fs::remove_dir_all(out).unwrap();
}

/// Rewrites one episode of `dir` with numpy (`edit` is Python acting on the dict `a`), updating
/// its sha256 in meta.json when `fix_sha`.
fn damage(dir: &Path, edit: &str, fix_sha: bool) {
    py(&format!(
        "import json, hashlib, io, numpy as np\n\
         d = '{dir}'; m = json.load(open(d + '/meta.json')); e = m['splits']['train'][0]\n\
         a = dict(np.load(d + '/' + e['file']))\n{edit}\n\
         buf = io.BytesIO(); np.savez_compressed(buf, **a); open(d + '/' + e['file'], 'wb').write(buf.getvalue())\n\
         if {fix}: e['sha256'] = hashlib.sha256(buf.getvalue()).hexdigest()\n\
         json.dump(m, open(d + '/meta.json', 'w'))",
        dir = dir.display(),
        fix = if fix_sha { "True" } else { "False" },
    ));
}

#[test]
fn damaged_datasets_give_named_errors() {
    let base = tmp("damage");
    collect(
        &[
            "dmc",
            "--task",
            "cheetah-run",
            "--policy",
            "random",
            "--episodes",
            "1",
            "--eval-episodes",
            "1",
            "--max-steps",
            "30",
        ],
        &base,
    );
    let cases = [
        ("a['obs'][5, 3] = np.nan", true, "'obs' holds NaN at step 5"),
        (
            "a['actions'] = a['actions'][:, :5]",
            true,
            "'actions' has shape [30, 5], expected [30, 6]",
        ),
        (
            "a['obs'] = a['obs'].astype(np.float64)",
            true,
            "expected float32",
        ),
        ("a['obs'][0, 0] += 1", false, "does not match meta.json"),
        ("del a['actions']", true, "no array 'actions'"),
    ];
    for (i, (edit, fix, needle)) in cases.iter().enumerate() {
        let dir = tmp(&format!("damage-{i}"));
        copy_dir(&base, &dir);
        damage(&dir, edit, *fix);
        let msg = format!(
            "{:#}",
            Dataset::load(&dir).expect_err("damaged dataset accepted")
        );
        assert!(
            msg.contains(needle) && msg.contains("ep_00000.npz"),
            "'{msg}' should name the file and say '{needle}'"
        );
        std::fs::remove_dir_all(dir).unwrap();
    }
    // A truncated file (sha fixed so the npz reader meets it).
    let dir = tmp("damage-trunc");
    copy_dir(&base, &dir);
    py(&format!(
        "import json, hashlib\nd = '{}'; m = json.load(open(d + '/meta.json')); e = m['splits']['train'][0]\n\
         b = open(d + '/' + e['file'], 'rb').read()[:500]; open(d + '/' + e['file'], 'wb').write(b)\n\
         e['sha256'] = hashlib.sha256(b).hexdigest(); json.dump(m, open(d + '/meta.json', 'w'))",
        dir.display()
    ));
    let msg = format!("{:#}", Dataset::load(&dir).unwrap_err());
    assert!(
        msg.contains("truncated") && msg.contains("ep_00000.npz"),
        "{msg}"
    );
    for d in [dir, base] {
        std::fs::remove_dir_all(d).unwrap();
    }
}

fn copy_dir(from: &Path, to: &Path) {
    for sub in ["", "train", "eval"] {
        std::fs::create_dir_all(to.join(sub)).unwrap();
        for entry in std::fs::read_dir(from.join(sub)).unwrap() {
            let p = entry.unwrap().path();
            if p.is_file() {
                std::fs::copy(&p, to.join(sub).join(p.file_name().unwrap())).unwrap();
            }
        }
    }
}

#[test]
fn horizons_cover_one_to_k_max() {
    for dist in [
        HorizonDist::Uniform,
        HorizonDist::LogUniform,
        HorizonDist::Mix,
    ] {
        let mut rng = Rng::new(5);
        let ks: Vec<usize> = (0..20_000).map(|_| sample_k(&mut rng, dist, 100)).collect();
        assert!(ks.iter().all(|&k| (1..=100).contains(&k)));
        assert!(ks.contains(&1) && ks.contains(&100), "{dist:?}");
        let short = ks.iter().filter(|&&k| k <= 10).count() as f64 / ks.len() as f64;
        match dist {
            HorizonDist::Uniform => assert!((short - 0.10).abs() < 0.02, "{short}"),
            HorizonDist::LogUniform => assert!(short > 0.45, "{short}"),
            HorizonDist::Mix => assert!((0.25..0.35).contains(&short), "{short}"),
        }
    }
}

/// The binary carries every file of `trainer/collect` and writes them out unchanged, so that an
/// installed `dpwm` collects away from the checkout.
#[test]
fn the_collectors_travel_with_the_binary() {
    let dir = python::collectors_dir().unwrap().join("collect");
    let source = Path::new(env!("CARGO_MANIFEST_DIR")).join("collect");
    let mut names: Vec<_> = std::fs::read_dir(&source)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .filter(|n| n != "__pycache__")
        .collect();
    names.sort();
    assert!(names.len() >= 6, "{names:?}");
    for name in names {
        let (want, got) = (source.join(&name), dir.join(&name));
        assert_eq!(
            std::fs::read(&want).unwrap(),
            std::fs::read(&got).unwrap_or_default(),
            "{} is not carried by the binary",
            want.display()
        );
    }
}
