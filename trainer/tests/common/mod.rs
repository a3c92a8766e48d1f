//! Helpers shared by the trainer's integration tests.
#![allow(dead_code)] // each test binary uses a subset

use std::path::{Path, PathBuf};

use burn::module::{Module, ModuleVisitor, Param};
use burn::tensor::Tensor;
use dpwm::Network;
use dpwm_trainer::python;

/// A fresh path under the temp dir, unique to this test process (nothing is created).
pub fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("dpwm-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// Runs the Python collector (`python -m collect ARGS --out OUT`) for real and asserts success.
pub fn collect(args: &[&str], out: &Path) {
    let status = python::collect_command(args, out)
        .expect("the collectors are written out")
        .status()
        .expect("python runs");
    assert!(status.success(), "collector failed: {args:?}");
}

/// A small real DeepMind Control dataset: `train` + `eval` random-action episodes of `steps`.
pub fn collect_random(task: &str, train: usize, eval: usize, steps: usize, out: &Path) {
    let (train, eval, steps) = (train.to_string(), eval.to_string(), steps.to_string());
    let args = [
        "dmc",
        "--task",
        task,
        "--policy",
        "random",
        "--episodes",
        &train,
        "--eval-episodes",
        &eval,
        "--max-steps",
        &steps,
    ];
    collect(&args, out);
}

/// A small real Pong dataset: `train` + `eval` episodes of at most `steps`.
pub fn collect_pong(train: usize, eval: usize, steps: usize, out: &Path) {
    let (train, eval, steps) = (train.to_string(), eval.to_string(), steps.to_string());
    let args = [
        "pong",
        "--episodes",
        &train,
        "--eval-episodes",
        &eval,
        "--max-steps",
        &steps,
    ];
    collect(&args, out);
}

/// Every parameter's values, in module order.
struct Values(Vec<f32>);

impl ModuleVisitor for Values {
    fn visit_float<const D: usize>(&mut self, param: &Param<Tensor<D>>) {
        self.0.extend(param.val().into_data().iter::<f32>());
    }
}

/// Every parameter's values of `net`, in module order.
pub fn parameters(net: &Network) -> Vec<f32> {
    let mut v = Values(vec![]);
    net.visit(&mut v);
    v.0
}
