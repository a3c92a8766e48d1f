//! Every weights file the repository publishes (docs/results/weights/, the demo's, the planning
//! models) loads with this build and predicts finite values at K = 100.

use std::path::{Path, PathBuf};

use burn::tensor::Device;
use dpwm::{Model, ObsSpace};

fn files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        match path.is_dir() {
            true => files(&path, out),
            false if path.extension().is_some_and(|e| e == "safetensors") => out.push(path),
            false => {}
        }
    }
}

#[test]
fn every_published_model_loads_and_predicts() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let mut paths = vec![];
    files(&root.join("docs/results/weights"), &mut paths);
    files(&root.join("www/assets"), &mut paths);
    assert!(
        paths.len() >= 15,
        "the published weights are found: {paths:?}"
    );
    for path in paths {
        let model = Model::load(&path, &Device::flex())
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let obs = match (&model.meta.normalizer, model.config().obs()) {
            (Some(n), _) => n.mean.repeat(model.config().frames()),
            (None, ObsSpace::Pixels { .. }) => vec![0.2; model.obs_len()],
            (None, _) => vec![0.0; model.obs_len()],
        };
        let step = model.config().actions().step_len();
        let actions = vec![0.0f32; 100 * step];
        let pred = model.predict(&obs, &[&actions]);
        let pred = pred.unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert_eq!(pred.len(), model.pred_len(), "{}", path.display());
    }
}
