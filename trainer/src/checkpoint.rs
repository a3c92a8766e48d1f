//! Checkpoints: the model's weights file and the Adam moments, written atomically, and a
//! `checkpoint.json` pointer written last.

use std::collections::HashMap;
use std::fs::OpenOptions;
use std::io::{BufRead, BufReader, Write};
use std::path::Path;

use anyhow::{Context, Result, bail};
use burn::tensor::{Device, Tensor, TensorData};
use dpwm::Model;
use safetensors::{Dtype, SafeTensors, tensor::TensorView};

use crate::optim::Adam;

/// Writes `bytes` to `path` through a temporary file and a rename: never a half-written file.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let tmp = path.with_extension("tmp");
    std::fs::write(&tmp, bytes).with_context(|| format!("cannot write {}", tmp.display()))?;
    std::fs::rename(&tmp, path).with_context(|| format!("cannot rename {}", tmp.display()))
}

fn f32s(t: &Tensor<1>) -> Vec<u8> {
    t.to_data()
        .try_to_vec::<f32>()
        .expect("moments are f32")
        .iter()
        .flat_map(|v| v.to_le_bytes())
        .collect()
}

pub fn save(dir: &Path, model: &Model, adam: &Adam, step: u64) -> Result<()> {
    write_atomic(
        &dir.join(format!("ckpt-{step}.safetensors")),
        &model.to_bytes()?,
    )?;
    let bytes: Vec<(String, Vec<u8>, usize)> = adam
        .moments
        .iter()
        .flat_map(|(k, (m, v))| {
            [
                (format!("m.{k}"), f32s(m), m.dims()[0]),
                (format!("v.{k}"), f32s(v), v.dims()[0]),
            ]
        })
        .collect();
    let views = bytes
        .iter()
        .map(|(k, b, n)| Ok((k.clone(), TensorView::new(Dtype::F32, vec![*n], b)?)))
        .collect::<Result<Vec<_>>>()?;
    let header = HashMap::from([(
        "adam".to_string(),
        serde_json::json!({"t": adam.t, "step": step}).to_string(),
    )]);
    write_atomic(
        &dir.join(format!("ckpt-{step}.adam.safetensors")),
        &safetensors::serialize(views, Some(header))?,
    )?;
    let previous = read_pointer(dir)?;
    write_atomic(
        &dir.join("checkpoint.json"),
        serde_json::json!({ "step": step }).to_string().as_bytes(),
    )?;
    if let Some(old) = previous.filter(|&s| s != step) {
        let _ = std::fs::remove_file(dir.join(format!("ckpt-{old}.safetensors")));
        let _ = std::fs::remove_file(dir.join(format!("ckpt-{old}.adam.safetensors")));
    }
    Ok(())
}

fn read_pointer(dir: &Path) -> Result<Option<u64>> {
    let path = dir.join("checkpoint.json");
    if !path.exists() {
        return Ok(None);
    }
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&path)?)
        .with_context(|| format!("{} does not parse", path.display()))?;
    Ok(Some(v["step"].as_u64().with_context(|| {
        format!("{} has no step", path.display())
    })?))
}

/// The latest checkpoint of `dir`, if any: the model (on `device`), Adam and the step.
pub fn load(dir: &Path, device: &Device) -> Result<Option<(Model, Adam, u64)>> {
    let Some(step) = read_pointer(dir)? else {
        return Ok(None);
    };
    let model = Model::load(&dir.join(format!("ckpt-{step}.safetensors")), device)?;
    let path = dir.join(format!("ckpt-{step}.adam.safetensors"));
    let bytes = std::fs::read(&path).with_context(|| format!("cannot read {}", path.display()))?;
    let file = SafeTensors::deserialize(&bytes)
        .with_context(|| format!("{} is not readable", path.display()))?;
    let (_, header) = SafeTensors::read_metadata(&bytes)?;
    let info: serde_json::Value = serde_json::from_str(
        header
            .metadata()
            .as_ref()
            .and_then(|m| m.get("adam"))
            .context("no adam metadata")?,
    )?;
    let mut adam = Adam {
        t: info["t"].as_u64().context("no t")?,
        ..Adam::default()
    };
    let tensor = |name: &str| -> Result<Tensor<1>> {
        let view = file.tensor(name)?;
        let v: Vec<f32> = view
            .data()
            .chunks_exact(4)
            .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
            .collect();
        let n = v.len();
        Ok(Tensor::from_data(
            TensorData::new(v, [n]),
            &device.clone().inner(),
        ))
    };
    for name in file.names() {
        if let Some(key) = name.strip_prefix("m.") {
            adam.moments.insert(
                key.to_string(),
                (tensor(name)?, tensor(&format!("v.{key}"))?),
            );
        }
    }
    if adam.moments.is_empty() && step > 0 {
        bail!("{} holds no moments", path.display());
    }
    Ok(Some((model, adam, step)))
}

/// `metrics.csv`, truncated to the rows up to `step` (so a resumed run rewrites what followed).
pub fn metrics_file(dir: &Path, step: u64) -> Result<std::fs::File> {
    let path = dir.join("metrics.csv");
    let mut kept = vec!["step,loss,lr,grad_norm,samples_per_s".to_string()];
    if step > 0 && path.exists() {
        let rows = BufReader::new(std::fs::File::open(&path)?).lines().skip(1);
        kept.extend(rows.map_while(|l| l.ok()).filter(|l| {
            l.split(',')
                .next()
                .and_then(|s| s.parse::<u64>().ok())
                .is_some_and(|s| s <= step)
        }));
    }
    let mut f = OpenOptions::new()
        .create(true)
        .write(true)
        .truncate(true)
        .open(&path)?;
    for l in kept {
        writeln!(f, "{l}")?;
    }
    Ok(f)
}
