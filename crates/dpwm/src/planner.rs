//! Model-predictive control over any world model: MPPI (Williams et al., 2017) in the elite form
//! of TD-MPC2 (Hansen et al., 2024), warm-started from the shifted previous plan.
//!
//! Each decision, from the current state `s_t` and a Gaussian over plans `N(μ, σ²)` of
//! `horizon` actions: `iterations` times, draw `samples` plans (the first is `μ` itself), predict
//! each one's states at every `stride`-th step with the model ([`Dynamics`]: a world model's
//! [`Model::predict_horizons`], or the true simulator),
//! score it by the task's reward on them, `R = Σ_p (h_p − h_{p−1}) r(ŝ_{t+h_p})` ([`Reward`]), keep the
//! `elites` best and refit `μ, σ` to them weighted by `exp((R − max R) / (temperature · sd R))`.
//! The first `replan` actions of `μ` are executed; `μ` shifted by as many steps (its last action
//! repeated) starts the next decision. Its arithmetic is the same on every target (`libm`, not
//! the platform's `exp` and `ln`): over a model in exact numerics, native and wasm builds choose
//! the same actions bit for bit.

use serde::{Deserialize, Serialize};

use crate::config::MAX_HORIZON;
use crate::config::{ActionSpace, Env, ObsSpace};
use crate::error::{Error, Result};
use crate::model::{MAX_CALL_QUERIES, MAX_CALL_STEPS, Model};
use crate::reward::Reward;
use crate::rng::Rng;

/// The planner's settings; every model is planned over with the same ones. (In JavaScript,
/// `minNoise` names `min_noise`.)
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PlanSettings {
    /// Plans drawn per iteration.
    pub samples: usize,
    /// Refits of the plan distribution per decision.
    pub iterations: usize,
    /// Actions per plan.
    pub horizon: usize,
    /// Plans the distribution is refitted to.
    pub elites: usize,
    /// `σ` at the start of each decision (actions lie in `[−1, 1]`).
    pub noise: f64,
    /// Smallest `σ` a refit may give.
    #[serde(alias = "minNoise")]
    pub min_noise: f64,
    /// Softness of the elites' weights, in units of their returns' standard deviation.
    pub temperature: f64,
    /// Actions executed per decision.
    pub replan: usize,
    /// The reward is read every `stride` steps of a plan (and at its end).
    pub stride: usize,
    pub seed: u64,
}

impl Default for PlanSettings {
    fn default() -> Self {
        Self {
            samples: 64,
            iterations: 2,
            horizon: 15,
            elites: 8,
            noise: 0.5,
            min_noise: 0.05,
            temperature: 0.5,
            replan: 1,
            stride: 3,
            seed: 0,
        }
    }
}

impl PlanSettings {
    /// Refuses settings no planner can run with, naming the setting.
    pub fn validate(&self) -> Result<()> {
        let bad = |msg: String| Err(Error::Config(format!("planner: {msg}")));
        let within = |name: &str, v: usize, lo: usize, hi: usize| match (lo..=hi).contains(&v) {
            true => Ok(()),
            false => bad(format!("{name} = {v} is outside {lo}..={hi}")),
        };
        within("samples", self.samples, 2, MAX_CALL_QUERIES)?;
        within("iterations", self.iterations, 1, 100)?;
        within("horizon", self.horizon, 1, MAX_HORIZON)?;
        within("elites", self.elites, 1, self.samples)?;
        within("replan", self.replan, 1, self.horizon)?;
        within("stride", self.stride, 1, self.horizon)?;
        if !(self.noise.is_finite() && self.noise > 0.0 && self.noise <= 2.0) {
            return bad(format!("noise = {} is outside (0, 2]", self.noise));
        }
        if !(self.min_noise.is_finite() && self.min_noise >= 0.0 && self.min_noise <= self.noise) {
            return bad(format!(
                "min_noise = {} is outside [0, noise = {}]",
                self.min_noise, self.noise
            ));
        }
        if !(self.temperature.is_finite() && self.temperature > 0.0) {
            return bad(format!(
                "temperature = {} is not positive",
                self.temperature
            ));
        }
        Ok(())
    }

    /// The steps whose predicted state is scored: every `stride`-th, and the last.
    pub fn horizons(&self) -> Vec<usize> {
        let mut h: Vec<usize> = (self.stride..=self.horizon).step_by(self.stride).collect();
        if h.last() != Some(&self.horizon) {
            h.push(self.horizon);
        }
        h
    }
}

/// What plans are scored on: the raw states after `horizons` steps of each action sequence
/// from the raw state `obs`, `seqs.len() × horizons.len()` states back to back. A world model
/// ([`Model::predict_horizons`]), or the true simulator (the planning page's MuJoCo rollouts, the
/// reference a learned model is measured against).
pub trait Dynamics {
    fn predict_horizons(
        &self,
        obs: &[f32],
        seqs: &[&[f32]],
        horizons: &[usize],
    ) -> Result<Vec<f32>>;
}

impl Dynamics for Model {
    fn predict_horizons(
        &self,
        obs: &[f32],
        seqs: &[&[f32]],
        horizons: &[usize],
    ) -> Result<Vec<f32>> {
        Model::predict_horizons(self, obs, seqs, horizons)
    }
}

/// What one decision chose.
#[derive(Clone, Debug, PartialEq)]
pub struct Decision {
    /// The `replan` actions to execute, `replan × A` values.
    pub actions: Vec<f32>,
    /// The plan `μ` after the last refit, `horizon × A`.
    pub plan: Vec<f32>,
    /// The predicted return of `μ`'s best-scored draw, `R` of the module docs.
    pub predicted_return: f32,
    /// Sequences the model predicted (`samples × iterations`).
    pub evaluations: usize,
}

/// MPPI over one model, for one episode at a time ([`Planner::reset`] between episodes).
#[derive(Clone, Debug)]
pub struct Planner {
    settings: PlanSettings,
    reward: Reward,
    action_dim: usize,
    /// `μ` and `σ` of the plan distribution.
    mean: Vec<f32>,
    std: Vec<f32>,
    rng: Rng,
    /// The decision in progress: the last proposed plans, iterations told, the best return.
    plans: Vec<Vec<f32>>,
    told: usize,
    best: f32,
}

impl Planner {
    /// A planner for `model` (a state model of a task with a [`Reward`], continuous actions).
    pub fn new(model: &Model, settings: PlanSettings) -> Result<Self> {
        let reward = Reward::for_env(&model.meta.env)?;
        let config = model.config();
        match (config.obs(), config.actions()) {
            (ObsSpace::State { dim }, ActionSpace::Continuous { .. })
                if dim == reward.state_len() && config.frames() == 1 =>
            {
                Self::for_task(&model.meta.env, settings)
            }
            (obs, actions) => Err(Error::Config(format!(
                "planner: {} needs a state model of {} values with continuous actions; this model has {obs:?} and {actions:?}",
                reward.env(),
                reward.state_len()
            ))),
        }
    }

    /// A planner for task `env` (one with a [`Reward`]) over any [`Dynamics`] of its states.
    pub fn for_task(env: &str, settings: PlanSettings) -> Result<Self> {
        settings.validate()?;
        let reward = Reward::for_env(env)?;
        let ActionSpace::Continuous { dim: action_dim } = Env::named(env)?.actions else {
            return Err(Error::Config(format!(
                "planner: {env} has discrete actions"
            )));
        };
        Ok(Self {
            mean: vec![0.0; settings.horizon * action_dim],
            std: vec![],
            rng: Rng::new(settings.seed),
            plans: vec![],
            told: 0,
            best: f32::NEG_INFINITY,
            settings,
            reward,
            action_dim,
        })
    }

    pub fn settings(&self) -> &PlanSettings {
        &self.settings
    }

    pub fn reward(&self) -> Reward {
        self.reward
    }

    /// A new episode: the plan back to zeros, the random stream back to its seed.
    pub fn reset(&mut self) {
        self.mean.fill(0.0);
        self.rng = Rng::new(self.settings.seed);
        (self.plans, self.told, self.best) = (vec![], 0, f32::NEG_INFINITY);
    }

    /// Chooses the next `replan` actions from the raw state `obs`, scoring plans on `model`:
    /// `iterations` rounds of [`Self::propose`] and [`Self::tell`], then [`Self::finish`].
    pub fn decide(&mut self, model: &(impl Dynamics + ?Sized), obs: &[f32]) -> Result<Decision> {
        for _ in 0..self.settings.iterations {
            self.propose();
            let states = self.predict(model, obs)?;
            self.tell(&states)?;
        }
        Ok(self.finish())
    }

    /// The next iteration's candidates (ask): `samples` plans, `μ` itself then `μ + σ ε` clipped
    /// to `[−1, 1]`, `σ` back to `noise` at a decision's first iteration. Their states at
    /// [`PlanSettings::horizons`] go to [`Self::tell`]; whoever predicts them (another thread, a
    /// Web Worker) only needs the plans.
    pub fn propose(&mut self) -> &[Vec<f32>] {
        if self.told == 0 {
            self.std = vec![self.settings.noise as f32; self.mean.len()];
        }
        let mut plans = vec![self.mean.clone()];
        for _ in 1..self.settings.samples {
            let plan = (self.mean.iter().zip(&self.std))
                .map(|(m, s)| (m + s * normal(&mut self.rng) as f32).clamp(-1.0, 1.0))
                .collect();
            plans.push(plan);
        }
        self.plans = plans;
        &self.plans
    }

    /// The proposed plans' raw states at the horizons, plan by plan (tell): scores each,
    /// `R = Σ_p (h_p − h_{p−1}) r(ŝ_{t+h_p})`, and refits `μ, σ` to the `elites` best weighted by
    /// `exp((R − max R) / (temperature · sd R))`.
    pub fn tell(&mut self, states: &[f32]) -> Result<()> {
        let s = self.settings.clone();
        let returns = self.returns(states)?;
        let mut order: Vec<usize> = (0..s.samples).collect();
        order.sort_by(|&a, &b| returns[b].total_cmp(&returns[a]).then(a.cmp(&b)));
        let elites = &order[..s.elites];
        self.best = returns[elites[0]];
        let values: Vec<f64> = elites.iter().map(|&i| returns[i] as f64).collect();
        let spread = sd(&values).max(1e-6);
        let w: Vec<f64> = (values.iter())
            .map(|v| libm::exp((v - values[0]) / (s.temperature * spread)))
            .collect();
        let total: f64 = w.iter().sum();
        for j in 0..self.mean.len() {
            let at = |e: usize| self.plans[elites[e]][j] as f64;
            let m = (0..elites.len()).map(|e| w[e] * at(e)).sum::<f64>() / total;
            let v = (0..elites.len())
                .map(|e| w[e] * (at(e) - m).powi(2))
                .sum::<f64>();
            self.mean[j] = m as f32;
            self.std[j] = ((v / total).sqrt() as f32).clamp(s.min_noise as f32, s.noise as f32);
        }
        self.told += 1;
        Ok(())
    }

    /// The decision after the tells: the first `replan` actions of `μ`; `μ` shifted by as many
    /// steps (its last action repeated) starts the next one.
    pub fn finish(&mut self) -> Decision {
        let (a, k, n) = (self.action_dim, self.settings.replan, self.mean.len());
        let decision = Decision {
            actions: self.mean[..k * a].to_vec(),
            plan: self.mean.clone(),
            predicted_return: self.best,
            evaluations: self.settings.samples * self.told,
        };
        let last = self.mean[n - a..].to_vec();
        self.mean.rotate_left(k * a);
        for step in self.mean[n - k * a..].chunks_mut(a) {
            step.copy_from_slice(&last);
        }
        self.told = 0;
        decision
    }

    /// The proposed plans' states at the horizons from `model`, in as few calls as its limits
    /// allow.
    fn predict(&self, model: &(impl Dynamics + ?Sized), obs: &[f32]) -> Result<Vec<f32>> {
        let horizons = self.settings.horizons();
        let per_call = (MAX_CALL_STEPS / self.settings.horizon)
            .min(MAX_CALL_QUERIES / horizons.len())
            .max(1);
        let mut states = Vec::new();
        for chunk in self.plans.chunks(per_call) {
            let seqs: Vec<&[f32]> = chunk.iter().map(|p| p.as_slice()).collect();
            states.extend(model.predict_horizons(obs, &seqs, &horizons)?);
        }
        Ok(states)
    }

    /// `R` of each proposed plan from its states.
    fn returns(&self, states: &[f32]) -> Result<Vec<f32>> {
        let horizons = self.settings.horizons();
        let d = self.reward.state_len();
        let want = self.plans.len() * horizons.len() * d;
        if self.plans.is_empty() || states.len() != want {
            return Err(Error::Shape {
                what: "the plans' predicted states".into(),
                expected: format!(
                    "{} plans × {} horizons × {d} values (propose first)",
                    self.plans.len(),
                    horizons.len()
                ),
                got: states.len().to_string(),
            });
        }
        if let Some(index) = states.iter().position(|v| !v.is_finite()) {
            return Err(Error::Diverged {
                index,
                value: states[index],
            });
        }
        // Each scored state stands for the steps since the one before it.
        let weight: Vec<f32> = (horizons.iter().scan(0, |prev, &h| {
            let w = h - *prev;
            *prev = h;
            Some(w as f32)
        }))
        .collect();
        let returns = states.chunks(horizons.len() * d).map(|plan| {
            plan.chunks(d)
                .zip(&weight)
                .map(|(s, w)| w * self.reward.of(s))
                .sum()
        });
        Ok(returns.collect())
    }
}

/// A standard normal draw (Box–Muller) through `libm`, so that native and wasm builds draw the
/// same plans (`std`'s `ln` and `cos` are the platform's).
fn normal(rng: &mut Rng) -> f64 {
    let u1 = 1.0 - rng.uniform();
    let u2 = rng.uniform();
    (-2.0 * libm::log(u1)).sqrt() * libm::cos(core::f64::consts::TAU * u2)
}

/// The standard deviation of `v`.
fn sd(v: &[f64]) -> f64 {
    let m = v.iter().sum::<f64>() / v.len() as f64;
    (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / v.len() as f64).sqrt()
}
