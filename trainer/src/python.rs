//! Running the Python collectors (`trainer/collect`). Their sources are compiled into the
//! binary and written out next to the run when needed, so an installed `dpwm` works away from
//! the source checkout.

use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::Context;

/// The `collect` package, file by file.
const COLLECT: [(&str, &str); 7] = [
    ("__init__.py", include_str!("../collect/__init__.py")),
    ("__main__.py", include_str!("../collect/__main__.py")),
    ("common.py", include_str!("../collect/common.py")),
    ("dmc.py", include_str!("../collect/dmc.py")),
    ("pong.py", include_str!("../collect/pong.py")),
    ("serve.py", include_str!("../collect/serve.py")),
    (
        "requirements.txt",
        include_str!("../collect/requirements.txt"),
    ),
];

/// A directory holding this binary's `collect` package (written once per version of its
/// sources, atomically, under the system's temporary directory).
pub fn collectors_dir() -> anyhow::Result<PathBuf> {
    let hash = COLLECT
        .iter()
        .fold(0xcbf2_9ce4_8422_2325u64, |h, (name, text)| {
            (name.bytes().chain(text.bytes()))
                .fold(h, |h, b| (h ^ b as u64).wrapping_mul(0x0100_0000_01b3))
        });
    let dir = std::env::temp_dir().join(format!("dpwm-collect-{hash:016x}"));
    if dir.join("collect/__main__.py").exists() {
        return Ok(dir);
    }
    // Unique per call: threads of one process (the tests) may write it at the same time.
    static CALLS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let call = CALLS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let pid = std::process::id();
    let tmp = std::env::temp_dir().join(format!("dpwm-collect-{hash:016x}.{pid}.{call}"));
    std::fs::create_dir_all(tmp.join("collect"))
        .with_context(|| format!("cannot create {}", tmp.display()))?;
    for (name, text) in COLLECT {
        std::fs::write(tmp.join("collect").join(name), text)
            .with_context(|| format!("cannot write the collectors to {}", tmp.display()))?;
    }
    // Another process may have written the same files first: then keep its copy.
    if std::fs::rename(&tmp, &dir).is_err() {
        let _ = std::fs::remove_dir_all(&tmp);
    }
    Ok(dir)
}

/// `$DPWM_PYTHON`, else the nearest `.venv/bin/python` in the current directory or above it
/// (what `make venv` makes in the checkout), else `python3`.
pub fn interpreter() -> PathBuf {
    if let Some(p) = std::env::var_os("DPWM_PYTHON") {
        return p.into();
    }
    let here = std::env::current_dir().unwrap_or_default();
    let venv = here
        .ancestors()
        .map(|d| d.join(".venv/bin/python"))
        .find(|p| p.exists());
    venv.unwrap_or_else(|| "python3".into())
}

/// `python -m collect ARGS --out OUT`, run from [`collectors_dir`].
pub fn collect_command(args: &[&str], out: &Path) -> anyhow::Result<Command> {
    let out = std::path::absolute(out).unwrap_or_else(|_| out.to_path_buf());
    let mut cmd = Command::new(interpreter());
    cmd.current_dir(collectors_dir()?)
        .arg("-m")
        .arg("collect")
        .args(args)
        .arg("--out")
        .arg(out);
    Ok(cmd)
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
