//! Every subcommand with missing, malformed and out-of-range arguments: a non-zero exit and one
//! line on stderr naming the problem; no traceback, panic, backtrace or chain of causes.

use std::path::Path;
use std::process::Command;

mod common;
use common::tmp;

/// Runs `dpwm args` with backtraces on (as a developer's shell may have them): (success,
/// stderr).
fn dpwm(args: &[&str]) -> (bool, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_dpwm"))
        .args(args)
        .env("RUST_BACKTRACE", "1")
        .output()
        .unwrap();
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stderr).to_string(),
    )
}

fn assert_one_line(args: &[&str], needle: &str) {
    let (ok, err) = dpwm(args);
    let lines: Vec<&str> = err.lines().filter(|l| !l.trim().is_empty()).collect();
    assert!(!ok, "dpwm {args:?} succeeded");
    assert_eq!(lines.len(), 1, "dpwm {args:?}: not one line:\n{err}");
    for bad in ["Traceback", "panicked", "backtrace", "Caused by"] {
        assert!(!err.contains(bad), "dpwm {args:?}: {bad}:\n{err}");
    }
    assert!(
        err.contains(needle),
        "dpwm {args:?}: '{needle}' not in '{err}'"
    );
}

fn write(path: &Path, text: &str) -> String {
    std::fs::write(path, text).unwrap();
    path.to_str().unwrap().to_string()
}

#[test]
fn every_subcommand_refuses_bad_arguments_in_one_line() {
    let root = tmp("cli-errors");
    std::fs::create_dir_all(&root).unwrap();
    let out = root.join("out");
    let out = out.to_str().unwrap();
    let garbage = write(&root.join("garbage.safetensors"), "not a weights file");
    let nope = root.join("nope").to_str().unwrap().to_string();
    let config = |name: &str, body: &str| {
        let text = format!("name = \"x\"\ndata = \"{nope}\"\n[model]\nkind = \"dpwm\"\n{body}");
        write(&root.join(format!("{name}.toml")), &text)
    };
    let k0 = config("k0", "[train]\nk_max = 0\n");
    let lr = config("lr", "[train]\nlr = -1.0\n");
    let bad_toml = config("bad", "[train\n");
    let horizons = config("horizons", "[eval]\nhorizons = [1, 5000]\n");
    let unknown = config("unknown", "[train]\nstepz = 3\n");
    let meta = root.join("meta");
    std::fs::create_dir_all(&meta).unwrap();
    write(&meta.join("meta.json"), "{\"format_version\": 1,");
    let meta = meta.to_str().unwrap();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec![], "subcommand"),
        (vec!["bogus"], "unrecognized subcommand 'bogus'"),
        (vec!["train"], "--config <CONFIG>"),
        (
            vec!["train", "--config"],
            "a value is required for '--config <CONFIG>'",
        ),
        (vec!["train", "--config", &nope], "cannot read config"),
        (vec!["train", "--config", &bad_toml], "TOML parse error"),
        (
            vec!["train", "--config", &k0],
            "train.k_max = 0 is outside 1..=1000",
        ),
        (vec!["train", "--config", &lr], "train.lr must be in (0, 1]"),
        (
            vec!["train", "--config", &horizons],
            "eval horizon = 5000 is outside 1..=1000",
        ),
        (vec!["train", "--config", &unknown], "unknown field `stepz`"),
        (
            vec!["train", "--config", &k0, "--resume", "x"],
            "unexpected argument 'x'",
        ),
        (vec!["eval"], "--weights <WEIGHTS>"),
        (
            vec!["eval", "--weights", &nope, "--data", &nope],
            "cannot read",
        ),
        (
            vec!["eval", "--weights", &garbage, "--data", &nope],
            "truncated",
        ),
        (
            vec!["eval", "--weights", &garbage, "--data", meta],
            "truncated",
        ),
        (
            vec![
                "eval",
                "--weights",
                &garbage,
                "--data",
                &nope,
                "--backend",
                "tpu",
            ],
            "backend 'tpu' is not in this build",
        ),
        (
            vec!["eval", "--weights", "w", "--data", "d", "--horizons", "0"],
            "--horizons: 0 is outside 1..=1000",
        ),
        (
            vec!["eval", "--weights", "w", "--data", "d", "--horizons", "1,x"],
            "invalid value 'x' for '--horizons <HORIZONS>'",
        ),
        (
            vec!["eval", "--weights", "w", "--data", "d", "--windows", "0"],
            "--windows: 0 is outside",
        ),
        (
            vec!["eval", "--weights", "w", "--data", "d", "--windows", "-5"],
            "unexpected argument '-5'",
        ),
        (
            vec!["eval", "--weights", "w", "--data", "d", "--seed", "1e99"],
            "invalid value '1e99'",
        ),
        (vec!["data"], "<DIR>"),
        (vec!["data", &nope], "meta.json"),
        (vec!["data", meta], "does not parse"),
        (vec!["episode"], "--weights <WEIGHTS>"),
        (
            vec![
                "episode",
                "--weights",
                &garbage,
                "--data",
                meta,
                "--steps",
                "x",
            ],
            "invalid value 'x'",
        ),
        (
            vec!["episode", "--weights", &garbage, "--data", meta],
            "truncated",
        ),
        (vec!["report"], "<RUNS>"),
        (vec!["report", &nope], "nope"),
        (
            vec!["report", &nope, "--horizons", "2000"],
            "--horizons: 2000 is outside",
        ),
        (
            vec!["repro", "--out"],
            "a value is required for '--out <OUT>'",
        ),
        (vec!["collect"], "<ARGS>"),
        (
            vec!["collect", "dmc", "--task", "walker-run"],
            "collect needs --out DIR",
        ),
        (vec!["collect", "dmc", "--out"], "--out needs a directory"),
        (
            vec!["collect", "atari", "--out", out],
            "invalid choice: 'atari'",
        ),
        (
            vec!["collect", "dmc", "--out", out],
            "the following arguments are required: --task",
        ),
        (
            vec!["collect", "dmc", "--task", "nope", "--out", out],
            "--task: invalid choice: 'nope' (choose from",
        ),
        (
            vec![
                "collect",
                "dmc",
                "--task",
                "walker-run",
                "--seed",
                "6022117",
                "--out",
                out,
            ],
            "--seed: 6022117 is outside 0..=4293",
        ),
        (
            vec!["collect", "pong", "--seed", "-1", "--out", out],
            "--seed: -1 is outside",
        ),
        (
            vec!["collect", "pong", "--episodes", "0", "--out", out],
            "--episodes: 0 is outside 1..=500000",
        ),
        (
            vec!["collect", "pong", "--max-steps", "x", "--out", out],
            "--max-steps: 'x' is not an integer",
        ),
    ];
    for (args, needle) in &cases {
        assert_one_line(args, needle);
    }
    std::fs::remove_dir_all(root).unwrap();
}

/// The collectors print progress and one summary line, no library warnings: loading hopper used
/// to log absl's `settotalmass` deprecation once per episode.
#[test]
fn collecting_hopper_prints_no_library_warnings() {
    let out = tmp("hopper-quiet");
    let status = Command::new(env!("CARGO_BIN_EXE_dpwm"))
        .args([
            "collect",
            "dmc",
            "--task",
            "hopper-hop",
            "--episodes",
            "2",
            "--eval-episodes",
            "1",
        ])
        .args(["--max-steps", "3", "--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&status.stderr);
    assert!(status.status.success(), "{err}");
    assert!(
        !err.contains("WARNING") && !err.contains("settotalmass"),
        "{err}"
    );
    std::fs::remove_dir_all(out).unwrap();
}
