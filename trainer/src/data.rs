//! Datasets in the format of `docs/data-format.md`: validated loading, normalization statistics,
//! seeded training windows `(o_t, a_{t:t+K−1}, o_{t+K})` and fixed evaluation windows.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use dpwm::{ActionSpace, ModelConfig, Normalizer, ObsSpace};
use serde::Deserialize;
use sha2::{Digest, Sha256};

/// `meta.json` (the fields the loader needs; the rest is provenance).
#[derive(Clone, Debug, Deserialize)]
pub struct DatasetMeta {
    pub format_version: u32,
    pub env: String,
    pub obs: ObsMeta,
    pub actions: ActionMeta,
    pub splits: Splits,
}

#[derive(Clone, Debug, Deserialize)]
pub struct ObsMeta {
    pub dtype: String,
    pub shape: Vec<usize>,
}

#[derive(Clone, Debug, Deserialize)]
pub struct ActionMeta {
    #[serde(rename = "type")]
    pub kind: String,
    pub dim: Option<usize>,
    pub n: Option<usize>,
}

#[derive(Clone, Debug, Deserialize)]
pub struct Splits {
    pub train: Vec<EpisodeMeta>,
    pub eval: Vec<EpisodeMeta>,
}

#[derive(Clone, Debug, Deserialize)]
pub struct EpisodeMeta {
    pub file: String,
    pub seed: u64,
    pub steps: usize,
    pub sha256: String,
}

/// Observations of one episode, `(T+1) × obs_len` values: states as f32, frames as u8 (HWC).
#[derive(Clone, Debug)]
pub enum Frames {
    F32(Vec<f32>),
    U8(Vec<u8>),
}

#[derive(Clone, Debug)]
pub struct Episode {
    pub file: String,
    pub steps: usize,
    pub obs: Frames,
    /// `T × step_len` values (discrete actions as whole numbers).
    pub actions: Vec<f32>,
    /// The environment's reward for each action, `T` values, where the file has them.
    pub rewards: Option<Vec<f32>>,
}

#[derive(Clone, Debug)]
pub struct Dataset {
    pub dir: PathBuf,
    pub meta: DatasetMeta,
    /// SHA-256 of `meta.json`, which lists the SHA-256 of every episode: the dataset's identity.
    pub hash: String,
    pub obs_space: ObsSpace,
    pub action_space: ActionSpace,
    pub train: Vec<Episode>,
    pub eval: Vec<Episode>,
}

impl Dataset {
    /// Reads and checks every episode against `meta.json`; any mismatch is an error naming the
    /// file and what is wrong. Nothing is skipped.
    pub fn load(dir: &Path) -> Result<Self> {
        let meta_path = dir.join("meta.json");
        let bytes = std::fs::read(&meta_path)
            .with_context(|| format!("cannot read {}", meta_path.display()))?;
        let meta: DatasetMeta = serde_json::from_slice(&bytes)
            .with_context(|| format!("{} does not parse", meta_path.display()))?;
        if meta.format_version != 1 {
            bail!(
                "{}: unknown dataset format version {}",
                meta_path.display(),
                meta.format_version
            );
        }
        let obs_space = match (meta.obs.dtype.as_str(), meta.obs.shape.as_slice()) {
            ("float32", &[dim]) => ObsSpace::State { dim },
            ("uint8", &[height, width, channels]) => ObsSpace::Pixels {
                channels,
                height,
                width,
            },
            (d, s) => bail!(
                "{}: unsupported observation dtype {d} with shape {s:?}",
                meta_path.display()
            ),
        };
        let action_space = match (meta.actions.kind.as_str(), meta.actions.dim, meta.actions.n) {
            ("continuous", Some(dim), _) => ActionSpace::Continuous { dim },
            ("discrete", _, Some(n)) => ActionSpace::Discrete { n },
            _ => bail!(
                "{}: actions need type continuous with dim, or discrete with n",
                meta_path.display()
            ),
        };
        dpwm::config::check_spaces(obs_space, action_space)
            .with_context(|| format!("{}", meta_path.display()))?;
        let read = |eps: &[EpisodeMeta]| {
            eps.iter()
                .map(|e| read_episode(dir, e, obs_space, action_space))
                .collect::<Result<Vec<_>>>()
        };
        let (train, eval) = (read(&meta.splits.train)?, read(&meta.splits.eval)?);
        if train.is_empty() {
            bail!(
                "{}: the training split has no episodes",
                meta_path.display()
            );
        }
        let hash = identity(&bytes)?;
        Ok(Self {
            dir: dir.to_path_buf(),
            meta,
            hash,
            obs_space,
            action_space,
            train,
            eval,
        })
    }

    pub fn obs_len(&self) -> usize {
        self.obs_space.numel()
    }

    /// Refuses a model whose observation or action space is not this dataset's; `what` names the
    /// model's config in the message (`model.config`, `<weights>: config`).
    pub fn check_fits(&self, config: &ModelConfig, what: &str) -> Result<()> {
        let dir = self.dir.display();
        if config.obs() != self.obs_space {
            bail!(
                "{what}.obs {:?} does not match the dataset's observations {:?} ({dir})",
                config.obs(),
                self.obs_space
            );
        }
        if config.actions() != self.action_space {
            bail!(
                "{what}.actions {:?} does not match the dataset's actions {:?} ({dir})",
                config.actions(),
                self.action_space
            );
        }
        Ok(())
    }

    /// Per-dimension mean/std over every training observation (states only).
    pub fn normalizer(&self) -> Result<Option<Normalizer>> {
        let ObsSpace::State { dim } = self.obs_space else {
            return Ok(None);
        };
        let mut rows = Vec::new();
        for e in &self.train {
            if let Frames::F32(v) = &e.obs {
                rows.extend_from_slice(v);
            }
        }
        Ok(Some(Normalizer::fit(&rows, dim)?))
    }
}

/// The dataset's identity: SHA-256 of `meta.json` without `collection` (how long collecting
/// took, which differs between two collections of the same episodes), as serde_json writes it.
fn identity(meta_json: &[u8]) -> Result<String> {
    let mut meta: serde_json::Value = serde_json::from_slice(meta_json)?;
    if let Some(fields) = meta.as_object_mut() {
        fields.remove("collection");
    }
    Ok(hex(&Sha256::digest(serde_json::to_vec(&meta)?)))
}

fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

/// Most steps an episode may have (an ALE or DeepMind Control episode has a few thousand).
const MAX_EPISODE_STEPS: usize = 10_000_000;

fn read_episode(
    dir: &Path,
    e: &EpisodeMeta,
    obs: ObsSpace,
    actions: ActionSpace,
) -> Result<Episode> {
    let path = dir.join(&e.file);
    let name = path.display().to_string();
    if !(1..=MAX_EPISODE_STEPS).contains(&e.steps) {
        bail!(
            "episode {name}: {} steps is outside 1..={MAX_EPISODE_STEPS}",
            e.steps
        );
    }
    let bytes = std::fs::read(&path).with_context(|| format!("episode {name}: cannot read"))?;
    let sha = hex(&Sha256::digest(&bytes));
    if sha != e.sha256 {
        bail!(
            "episode {name}: sha256 {sha} does not match meta.json ({})",
            e.sha256
        );
    }
    let mut npz = npyz::npz::NpzArchive::new(std::io::Cursor::new(bytes))
        .with_context(|| format!("episode {name}: not a readable .npz (truncated?)"))?;
    let obs_frames = read_obs(&mut npz, &name, e.steps, obs)?;
    let act = read_actions(&mut npz, &name, e.steps, actions)?;
    let rewards = read_rewards(&mut npz, &name, e.steps)?;
    Ok(Episode {
        file: e.file.clone(),
        steps: e.steps,
        obs: obs_frames,
        actions: act,
        rewards,
    })
}

/// The optional `rewards` array: `T` finite float32 values.
fn read_rewards(npz: &mut Npz, name: &str, steps: usize) -> Result<Option<Vec<f32>>> {
    if npz.by_name("rewards").ok().flatten().is_none() {
        return Ok(None);
    }
    let file = open(npz, name, "rewards")?;
    let dtype = dtype_str(&file.dtype());
    check_shape(name, "rewards", file.shape(), &[steps])?;
    if dtype != "<f4" {
        bail!("episode {name}: 'rewards' has dtype {dtype}, expected float32 (<f4)");
    }
    let v = f32s(raw(file, name, "rewards", steps * 4)?);
    check_finite(name, "rewards", &v, 1)?;
    Ok(Some(v))
}

type Npz = npyz::npz::NpzArchive<std::io::Cursor<Vec<u8>>>;

/// One array of an episode: its shape, dtype string and file, or an error naming what is missing.
fn open<'a>(
    npz: &'a mut Npz,
    name: &str,
    key: &str,
) -> Result<npyz::NpyFile<impl std::io::Read + 'a>> {
    npz.by_name(key)
        .with_context(|| format!("episode {name}: array '{key}' is unreadable (truncated?)"))?
        .with_context(|| format!("episode {name}: no array '{key}'"))
}

fn dtype_str(d: &npyz::DType) -> String {
    match d {
        npyz::DType::Plain(t) => t.to_string(),
        other => format!("{other:?}"),
    }
}

fn check_shape(name: &str, key: &str, got: &[u64], expected: &[usize]) -> Result<()> {
    let got: Vec<usize> = got.iter().map(|&d| d as usize).collect();
    if got != expected {
        bail!("episode {name}: '{key}' has shape {got:?}, expected {expected:?}");
    }
    Ok(())
}

fn check_finite(name: &str, key: &str, values: &[f32], row: usize) -> Result<()> {
    if let Some(i) = values.iter().position(|v| !v.is_finite()) {
        bail!(
            "episode {name}: '{key}' holds {} at step {}",
            values[i],
            i / row.max(1)
        );
    }
    Ok(())
}

/// The array's data as stored (C order, little-endian), read in one go: decoding element by
/// element took minutes for a Pong dataset.
fn raw(
    file: npyz::NpyFile<impl std::io::Read>,
    name: &str,
    key: &str,
    bytes: usize,
) -> Result<Vec<u8>> {
    if file.order() != npyz::Order::C {
        bail!("episode {name}: '{key}' is stored in Fortran order, expected C order");
    }
    // No more than the shape's bytes are read (and one more, to see that there is no more): a
    // header may claim any shape, the data decides what is allocated.
    let mut v = Vec::new();
    let mut data = std::io::Read::take(file.into_inner(), bytes as u64 + 1);
    std::io::Read::read_to_end(&mut data, &mut v)
        .with_context(|| format!("episode {name}: '{key}' data is unreadable (truncated?)"))?;
    if v.len() != bytes {
        bail!(
            "episode {name}: '{key}' holds {} bytes, expected {bytes} (truncated?)",
            v.len()
        );
    }
    Ok(v)
}

fn f32s(bytes: Vec<u8>) -> Vec<f32> {
    bytes
        .chunks_exact(4)
        .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
        .collect()
}

fn read_obs(npz: &mut Npz, name: &str, steps: usize, space: ObsSpace) -> Result<Frames> {
    let file = open(npz, name, "obs")?;
    let dtype = dtype_str(&file.dtype());
    let shape = file.shape().to_vec();
    match space {
        ObsSpace::State { dim } => {
            check_shape(name, "obs", &shape, &[steps + 1, dim])?;
            if dtype != "<f4" {
                bail!("episode {name}: 'obs' has dtype {dtype}, expected float32 (<f4)");
            }
            let v = f32s(raw(file, name, "obs", (steps + 1) * dim * 4)?);
            check_finite(name, "obs", &v, dim)?;
            Ok(Frames::F32(v))
        }
        ObsSpace::Pixels {
            channels,
            height,
            width,
        } => {
            check_shape(name, "obs", &shape, &[steps + 1, height, width, channels])?;
            if dtype != "|u1" {
                bail!("episode {name}: 'obs' has dtype {dtype}, expected uint8 (|u1)");
            }
            let n = (steps + 1) * height * width * channels;
            Ok(Frames::U8(raw(file, name, "obs", n)?))
        }
    }
}

fn read_actions(npz: &mut Npz, name: &str, steps: usize, space: ActionSpace) -> Result<Vec<f32>> {
    let file = open(npz, name, "actions")?;
    let dtype = dtype_str(&file.dtype());
    let shape = file.shape().to_vec();
    match space {
        ActionSpace::Continuous { dim } => {
            check_shape(name, "actions", &shape, &[steps, dim])?;
            if dtype != "<f4" {
                bail!("episode {name}: 'actions' has dtype {dtype}, expected float32 (<f4)");
            }
            let v = f32s(raw(file, name, "actions", steps * dim * 4)?);
            check_finite(name, "actions", &v, dim)?;
            Ok(v)
        }
        ActionSpace::Discrete { n } => {
            check_shape(name, "actions", &shape, &[steps])?;
            if dtype != "|u1" {
                bail!("episode {name}: 'actions' has dtype {dtype}, expected uint8 (|u1)");
            }
            let v = raw(file, name, "actions", steps)?;
            if let Some(t) = v.iter().position(|&a| a as usize >= n) {
                bail!(
                    "episode {name}: action {} at step {t} is not one of 0..{n}",
                    v[t]
                );
            }
            Ok(v.into_iter().map(f32::from).collect())
        }
    }
}
