//! One self-describing `.safetensors` file per model (see `docs/weights-format.md`).
//!
//! Tensors are named as the PyTorch `state_dict` of the same architecture: burn module paths
//! joined by `.`, Linear weights stored `[out, in]`, LayerNorm/GroupNorm `gamma`/`beta` stored as
//! `weight`/`bias`. The metadata key `dpwm` holds [`Metadata`] as JSON.

use std::collections::{HashMap, HashSet};

use burn::module::{Module, Param};
use burn::tensor::{Device, Tensor, TensorData};
use safetensors::{Dtype, SafeTensors, tensor::TensorView};
use serde::{Deserialize, Serialize};

use crate::config::{ActionSpace, ModelConfig, ObsSpace};
use crate::error::{Error, Result};
use crate::input::Normalizer;
use crate::network::Network;
use crate::param_path::{self, ParamMapper, ParamPath, ParamVisitor};

/// Version of this layout; files of another version are refused.
pub const FORMAT_VERSION: u32 = 1;
/// Key of the JSON metadata in the safetensors header.
pub const METADATA_KEY: &str = "dpwm";
/// Largest weights file read: [`crate::network::MAX_PARAMETERS`] f32 values and a header of
/// at most 100 MB (safetensors' own limit).
pub const MAX_FILE_BYTES: usize = crate::network::MAX_PARAMETERS * 4 + 100_000_000;

/// Everything but the tensors: enough to rebuild the model and to know where it came from.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Metadata {
    pub format_version: u32,
    /// `dpwm`, `one_step`, `adm` or `mosim` (the same as `config.kind`).
    pub kind: String,
    /// Environment name, e.g. `cheetah-run` or `pong`.
    pub env: String,
    pub obs_space: ObsSpace,
    pub action_space: ActionSpace,
    pub config: ModelConfig,
    /// State statistics (`None` for pixels, which stay in `[0, 1]`).
    pub normalizer: Option<Normalizer>,
    pub provenance: Provenance,
}

/// How the weights were made.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Provenance {
    /// SHA-256 of the training dataset's manifest (empty for an untrained model).
    pub dataset_hash: String,
    /// Largest training horizon.
    pub k_max: usize,
    /// Optimizer steps taken.
    pub steps: u64,
    pub seed: u64,
}

impl Metadata {
    pub fn new(
        config: ModelConfig,
        env: &str,
        normalizer: Option<Normalizer>,
        provenance: Provenance,
    ) -> Self {
        Self {
            format_version: FORMAT_VERSION,
            kind: config.kind().to_string(),
            env: env.to_string(),
            obs_space: config.obs(),
            action_space: config.actions(),
            config,
            normalizer,
            provenance,
        }
    }

    fn check(&self) -> Result<()> {
        if self.format_version != FORMAT_VERSION {
            return Err(Error::Weights(format!(
                "unknown format version {} (this build reads {FORMAT_VERSION})",
                self.format_version
            )));
        }
        self.config.validate()?;
        if self.kind != self.config.kind()
            || self.obs_space != self.config.obs()
            || self.action_space != self.config.actions()
        {
            return Err(Error::Weights(
                "metadata kind/obs_space/action_space disagree with its config".into(),
            ));
        }
        match (&self.normalizer, self.config.obs()) {
            (Some(n), ObsSpace::State { dim }) => n.check(dim),
            (None, ObsSpace::Pixels { .. }) => Ok(()),
            _ => Err(Error::Weights(
                "state models need a normalizer, pixel models none".into(),
            )),
        }
    }
}

/// The stored name of the parameter at `at` and whether it is stored transposed.
fn tensor_name(at: &ParamPath) -> (String, bool) {
    let (layer, last, path) = (at.layer(), at.name(), at.fields());
    let is_norm = matches!(layer, "Struct:LayerNorm" | "Struct:GroupNorm");
    let renamed = match (is_norm, last) {
        (true, "gamma") => "weight",
        (true, "beta") => "bias",
        _ => last,
    };
    let mut parts = path[..path.len().saturating_sub(1)].to_vec();
    parts.push(renamed.to_string());
    (
        parts.join("."),
        layer == "Struct:Linear" && last == "weight",
    )
}

#[derive(Default)]
struct Collect {
    tensors: Vec<(String, Vec<usize>, Vec<u8>)>,
}

impl ParamVisitor for Collect {
    fn param<const D: usize>(&mut self, at: &ParamPath, param: &Param<Tensor<D>>) {
        let (name, transposed) = tensor_name(at);
        let mut tensor = param.val();
        if transposed {
            tensor = tensor.swap_dims(0, 1);
        }
        let shape = tensor.dims().to_vec();
        let values = tensor
            .into_data()
            .try_into_vec::<f32>()
            .expect("parameters are f32");
        self.tensors.push((
            name,
            shape,
            values.iter().flat_map(|v| v.to_le_bytes()).collect(),
        ));
    }
}

struct Load<'a> {
    file: &'a SafeTensors<'a>,
    used: HashSet<String>,
    errors: Vec<String>,
}

impl ParamMapper for Load<'_> {
    fn param<const D: usize>(
        &mut self,
        at: &ParamPath,
        param: Param<Tensor<D>>,
    ) -> Param<Tensor<D>> {
        let (name, transposed) = tensor_name(at);
        // Shapes from `lazy_shape`: the loaded values replace the initial ones unseen.
        let dims = param.lazy_shape().dims::<D>();
        let mut expected = dims;
        if transposed {
            expected.swap(0, 1);
        }
        let view = match self.file.tensor(&name) {
            Ok(view) => view,
            Err(_) => {
                self.errors.push(format!(
                    "missing tensor '{name}' (expected shape {expected:?})"
                ));
                return param;
            }
        };
        self.used.insert(name.clone());
        if view.dtype() != Dtype::F32 {
            self.errors.push(format!(
                "tensor '{name}' has dtype {:?}, expected F32",
                view.dtype()
            ));
            return param;
        }
        if view.shape() != expected {
            self.errors.push(format!(
                "tensor '{name}' has shape {:?}, expected {expected:?}",
                view.shape()
            ));
            return param;
        }
        let values: Vec<f32> = view
            .data()
            .chunks_exact(4)
            .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
            .collect();
        if let Some(i) = values.iter().position(|v| !v.is_finite()) {
            self.errors.push(format!(
                "tensor '{name}' holds a non-finite value at index {i}"
            ));
            return param;
        }
        // Transpose on the host: a transposed view would change the matmul's summation order,
        // and a loaded model must predict bit-identically to the saved one.
        let (values, dims) = match transposed {
            true => (transpose(&values, expected[0], expected[1]), dims),
            false => (values, expected),
        };
        let tensor = Tensor::<D>::from_data(TensorData::new(values, dims), &param.lazy_device());
        let id = param.id;
        param.transform_for_load(tensor, id)
    }
}

/// `[rows, cols]` → `[cols, rows]`, row-major, in 32 × 32 tiles (a row-by-row transpose of a
/// large matrix writes one cache line per element; docs/benchmarks.md measures the load).
fn transpose(values: &[f32], rows: usize, cols: usize) -> Vec<f32> {
    const TILE: usize = 32;
    let mut out = vec![0.0; values.len()];
    for r0 in (0..rows).step_by(TILE) {
        for c0 in (0..cols).step_by(TILE) {
            for r in r0..(r0 + TILE).min(rows) {
                for c in c0..(c0 + TILE).min(cols) {
                    out[c * rows + r] = values[r * cols + c];
                }
            }
        }
    }
    out
}

fn load_module<M: Module>(module: M, file: &SafeTensors) -> Result<M> {
    let mut load = Load {
        file,
        used: HashSet::new(),
        errors: vec![],
    };
    let module = param_path::map(module, &mut load);
    if let Some(first) = load.errors.first() {
        let more = load.errors.len() - 1;
        return Err(Error::Weights(if more > 0 {
            format!("{first} (and {more} more problems)")
        } else {
            first.clone()
        }));
    }
    let mut extra: Vec<&str> = file
        .names()
        .into_iter()
        .filter(|n| !load.used.contains(*n))
        .collect();
    extra.sort();
    match extra.first() {
        Some(name) => Err(Error::Weights(format!(
            "unexpected tensor '{name}' ({} tensors this model does not have)",
            extra.len()
        ))),
        None => Ok(module),
    }
}

fn collect(network: &Network) -> Collect {
    let mut collect = Collect::default();
    match network {
        Network::Dpwm(m) => param_path::visit(m, &mut collect),
        Network::OneStep(m) => param_path::visit(m, &mut collect),
        Network::Adm(m) => param_path::visit(m, &mut collect),
        Network::MoSim(m) => param_path::visit(m, &mut collect),
    }
    collect
}

/// Stored name and shape of every tensor of `network`, in file order.
pub fn tensor_shapes(network: &Network) -> Vec<(String, Vec<usize>)> {
    collect(network)
        .tensors
        .into_iter()
        .map(|(name, shape, _)| (name, shape))
        .collect()
}

/// A 64-bit FNV-1a hash of a weights file's bytes: ties encodings to exact weights.
pub fn fingerprint(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ b as u64).wrapping_mul(0x0100_0000_01b3)
    })
}

/// `network` and its metadata as safetensors bytes.
pub fn to_bytes(network: &Network, meta: &Metadata) -> Result<Vec<u8>> {
    let collected = collect(network);
    let views = collected
        .tensors
        .iter()
        .map(|(name, shape, bytes)| {
            Ok((
                name.clone(),
                TensorView::new(Dtype::F32, shape.clone(), bytes)
                    .map_err(|e| Error::Weights(e.to_string()))?,
            ))
        })
        .collect::<Result<Vec<_>>>()?;
    let json = serde_json::to_string(meta).map_err(|e| Error::Weights(e.to_string()))?;
    // One header entry only: safetensors writes its map in hash order, so a second key would
    // make the bytes of the same model differ from run to run.
    let header = HashMap::from([(METADATA_KEY.to_string(), json)]);
    safetensors::serialize(views, Some(header)).map_err(|e| Error::Weights(e.to_string()))
}

/// The network and metadata of safetensors bytes, refusing any file that does not match its
/// metadata.
pub fn from_bytes(bytes: &[u8], device: &Device) -> Result<(Network, Metadata)> {
    if bytes.len() > MAX_FILE_BYTES {
        return Err(Error::Weights(format!(
            "{} bytes: larger than any model this build reads ({MAX_FILE_BYTES} bytes)",
            bytes.len()
        )));
    }
    let file = SafeTensors::deserialize(bytes).map_err(|e| {
        Error::Weights(format!(
            "not a readable safetensors file ({e}); is it truncated?"
        ))
    })?;
    let (_, header) =
        SafeTensors::read_metadata(bytes).map_err(|e| Error::Weights(e.to_string()))?;
    let json = header
        .metadata()
        .as_ref()
        .and_then(|m| m.get(METADATA_KEY))
        .ok_or_else(|| {
            Error::Weights(format!(
                "no '{METADATA_KEY}' metadata: not a dpwm weights file"
            ))
        })?;
    let meta: Metadata = serde_json::from_str(json)
        .map_err(|e| Error::Weights(format!("metadata does not parse: {e}")))?;
    meta.check()?;
    let network = match Network::build(&meta.config, device)? {
        Network::Dpwm(m) => Network::Dpwm(load_module(m, &file)?),
        Network::OneStep(m) => Network::OneStep(load_module(m, &file)?),
        Network::Adm(m) => Network::Adm(load_module(m, &file)?),
        Network::MoSim(m) => Network::MoSim(load_module(m, &file)?),
    };
    Ok((network, meta))
}
