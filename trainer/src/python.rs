//! Running the Python collectors (`trainer/collect`).

use std::path::{Path, PathBuf};
use std::process::Command;

/// The trainer directory (holds the `collect` package).
pub fn trainer_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// `$DPWM_PYTHON`, else the workspace's `.venv` (made by `make venv`), else `python3`.
pub fn interpreter() -> PathBuf {
    if let Some(p) = std::env::var_os("DPWM_PYTHON") {
        return p.into();
    }
    let venv = trainer_dir().join("../.venv/bin/python");
    if venv.exists() {
        venv
    } else {
        "python3".into()
    }
}

/// `python -m collect ARGS --out OUT`, run from `trainer/`.
pub fn collect_command(args: &[&str], out: &Path) -> Command {
    let out = std::path::absolute(out).unwrap_or_else(|_| out.to_path_buf());
    let mut cmd = Command::new(interpreter());
    cmd.current_dir(trainer_dir())
        .arg("-m")
        .arg("collect")
        .args(args)
        .arg("--out")
        .arg(out);
    cmd
}

/// Checks that the interpreter has the collectors' packages, with an error saying how to get them.
pub fn check() -> anyhow::Result<()> {
    let py = interpreter();
    let out = Command::new(&py)
        .args(["-c", "import numpy, mujoco, dm_control, ale_py, gymnasium"])
        .output();
    match out {
        Ok(o) if o.status.success() => Ok(()),
        Ok(o) => anyhow::bail!(
            "{} lacks the collectors' packages ({}); run `make venv` or `pip install -r trainer/collect/requirements.txt`",
            py.display(),
            String::from_utf8_lossy(&o.stderr)
                .lines()
                .last()
                .unwrap_or("")
        ),
        Err(e) => anyhow::bail!(
            "cannot run {} ({e}); install Python 3 and run `make venv`",
            py.display()
        ),
    }
}
