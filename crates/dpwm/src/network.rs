//! [`Network`]: one of the networks this crate builds, behind [`WorldModel`].

use burn::module::Module;
use burn::tensor::{Device, Tensor};

use crate::baselines::{Adm, MoSim, OneStep};
use crate::config::ModelConfig;
use crate::dpwm::Dpwm;
use crate::error::{Error, Result};
use crate::init::reinit;
use crate::input::ActionBatch;
use crate::track;
use crate::world_model::{Target, WorldModel};

/// Most parameters a network may have (2^27, 512 MiB of f32: within wasm's 4 GiB with room for
/// the file and the activations).
pub const MAX_PARAMETERS: usize = 1 << 27;

/// One of the networks this crate builds.
// One value per model, never in a collection: the size difference does not matter.
#[allow(clippy::large_enum_variant)]
#[derive(burn::module::Module, Debug)]
pub enum Network {
    Dpwm(Dpwm),
    OneStep(OneStep),
    Adm(Adm),
    MoSim(MoSim),
}

impl Network {
    /// Builds the network for `config` with weights drawn from `seed`.
    pub fn new(config: &ModelConfig, seed: u64, device: &Device) -> Result<Self> {
        Ok(reinit(Self::build(config, device)?, seed))
    }

    /// This network of `from` as one of `to` (a warm start: the trainer's `train.init`): the same
    /// config, or a DPWM grown to `to` — a one-frame one reading more frames
    /// ([`crate::obs::ObsEncoder::reading_frames`]: it starts where it was), one without a skip
    /// path given `to`'s, closed ([`Dpwm::with_skip`], drawn from `seed`), one without a ball head
    /// given one, or one whose head does not read the ball's course given `to`'s that does: a
    /// new head, closed ([`Dpwm::with_ball`]); a head that reads the course keeps its weights
    /// given `to`'s bouncing line ([`Dpwm::bouncing`]), and any head `to`'s way of drawing its
    /// ball ([`Dpwm::set_sharp`]). `None` where `to` is another model.
    pub fn grown_to(self, from: &ModelConfig, to: &ModelConfig, seed: u64) -> Option<Self> {
        let mut read_as = from.clone();
        let (mut widen, mut skip, mut ball, mut line) = (None, None, None, None);
        if let (ModelConfig::Dpwm(a), ModelConfig::Dpwm(b)) = (&mut read_as, to) {
            if a.frames == 1 && b.frames > 1 {
                a.frames = b.frames;
                widen = Some(b.frames);
            }
            if a.skip == 0 && b.skip > 0 {
                a.skip = b.skip;
                skip = Some(b);
            }
            if !a.ball && b.ball {
                a.ball = true;
                a.ball_track = b.ball_track;
                ball = Some(b);
            }
            if a.ball && !a.ball_track && b.ball_track {
                a.ball_track = true;
                a.ball_bounce = b.ball_bounce;
                a.ball_serve = b.ball_serve;
                ball = Some(b);
            }
            // The line's options turn on over the same weights; a model's never turn off.
            if a.ball_track && b.ball_track {
                let on = (a.ball_bounce || b.ball_bounce, a.ball_serve || b.ball_serve);
                if on != (a.ball_bounce, a.ball_serve) {
                    (a.ball_bounce, a.ball_serve) = on;
                    line = Some(track::Line {
                        bounce: on.0,
                        serve: on.1,
                    });
                }
            }
            if a.ball && b.ball {
                a.ball_sharp = b.ball_sharp;
            }
        }
        if &read_as != to {
            return None;
        }
        Some(match self {
            Network::Dpwm(mut d) => {
                if let Some(frames) = widen {
                    d.obs_encoder = d.obs_encoder.reading_frames(frames);
                }
                if let Some(c) = skip {
                    d = d.with_skip(c, seed);
                }
                if let Some(c) = ball {
                    d = d.with_ball(c, seed.wrapping_add(1));
                }
                if let Some(line) = line {
                    d = d.with_line(line);
                }
                if let ModelConfig::Dpwm(c) = to {
                    d.set_sharp(c.ball_sharp);
                }
                Network::Dpwm(d)
            }
            network => network,
        })
    }

    /// The network for `config` with its parameters still uninitialized (burn's lazy `Param`s):
    /// a loader fills them in without drawing initial values first.
    /// Refuses a network of more than [`MAX_PARAMETERS`] before allocating any of them.
    pub(crate) fn build(config: &ModelConfig, device: &Device) -> Result<Self> {
        config.validate()?;
        let network = match config {
            ModelConfig::Dpwm(c) => Network::Dpwm(Dpwm::new(c, device)),
            ModelConfig::OneStep(c) => Network::OneStep(OneStep::new(c, device)),
            ModelConfig::Adm(c) => Network::Adm(Adm::new(c, device)),
            ModelConfig::Mosim(c) => Network::MoSim(MoSim::new(c, device)),
        };
        match network.num_params() {
            n if n > MAX_PARAMETERS => Err(Error::Config(format!(
                "{n} parameters: more than the {MAX_PARAMETERS} a model may have"
            ))),
            _ => Ok(network),
        }
    }

    /// The number of parameters `config` builds, counted without allocating any; an error where
    /// [`Network::new`] would refuse it.
    pub fn parameters(config: &ModelConfig, device: &Device) -> Result<usize> {
        Ok(Self::build(config, device)?.num_params())
    }

    fn inner(&self) -> &dyn WorldModel {
        match self {
            Network::Dpwm(m) => m,
            Network::OneStep(m) => m,
            Network::Adm(m) => m,
            Network::MoSim(m) => m,
        }
    }
}

impl WorldModel for Network {
    fn forward(&self, obs: Tensor<2>, actions: &ActionBatch) -> Tensor<2> {
        self.inner().forward(obs, actions)
    }
    fn rollout(&self, obs: Tensor<2>, actions: &ActionBatch) -> Tensor<2> {
        self.inner().rollout(obs, actions)
    }
    fn prefixes(&self, obs: Tensor<2>, actions: &ActionBatch) -> Tensor<2> {
        self.inner().prefixes(obs, actions)
    }
    fn encode(&self, obs: Tensor<2>) -> Tensor<2> {
        self.inner().encode(obs)
    }
    fn rollout_encoded(&self, s: Tensor<2>, actions: &ActionBatch) -> Tensor<2> {
        self.inner().rollout_encoded(s, actions)
    }
    fn predict_horizons(
        &self,
        obs: Tensor<2>,
        actions: &ActionBatch,
        horizons: &[usize],
    ) -> Tensor<2> {
        self.inner().predict_horizons(obs, actions, horizons)
    }
    fn endpoint_loss(&self, obs: Tensor<2>, actions: &ActionBatch, target: Target) -> Tensor<1> {
        self.inner().endpoint_loss(obs, actions, target)
    }
    fn horizons_loss(
        &self,
        obs: Tensor<2>,
        actions: &ActionBatch,
        horizons: &[usize],
        target: Target,
    ) -> Tensor<1> {
        self.inner().horizons_loss(obs, actions, horizons, target)
    }
}
