//! `dpwm plan`: episodes in the real simulator (the collectors' dm_control environment, one
//! long-lived `python -m collect serve` process) with [`dpwm::Planner`] choosing every action.
//! Each finished episode is saved as a dataset episode (docs/data-format.md) and `meta.json`
//! and `plan.json` are rewritten atomically, so a killed run resumes at the episode it was in.

use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, ChildStdout, Stdio};
use std::time::Instant;

use anyhow::{Context, Result, bail};
use dpwm::{Model, PlanSettings, Planner};
use serde::{Deserialize, Serialize};
use serde_json::{Value, json};

use crate::checkpoint::write_atomic;
use crate::python;

/// The planner's settings on the command line (defaults: [`PlanSettings::default`]).
#[derive(clap::Args)]
pub struct PlanArgs {
    #[arg(long, default_value_t = PlanSettings::default().samples)]
    samples: usize,
    #[arg(long, default_value_t = PlanSettings::default().iterations)]
    iterations: usize,
    #[arg(long, default_value_t = PlanSettings::default().horizon)]
    horizon: usize,
    #[arg(long, default_value_t = PlanSettings::default().elites)]
    elites: usize,
    #[arg(long, default_value_t = PlanSettings::default().noise)]
    noise: f64,
    #[arg(long, default_value_t = PlanSettings::default().min_noise)]
    min_noise: f64,
    #[arg(long, default_value_t = PlanSettings::default().temperature)]
    temperature: f64,
    #[arg(long, default_value_t = PlanSettings::default().replan)]
    replan: usize,
    #[arg(long, default_value_t = PlanSettings::default().stride)]
    stride: usize,
}

impl PlanArgs {
    pub fn settings(&self, seed: u64) -> PlanSettings {
        PlanSettings {
            samples: self.samples,
            iterations: self.iterations,
            horizon: self.horizon,
            elites: self.elites,
            noise: self.noise,
            min_noise: self.min_noise,
            temperature: self.temperature,
            replan: self.replan,
            stride: self.stride,
            seed,
        }
    }
}

/// One planned episode, as `plan.json` lists it.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct EpisodeResult {
    pub seed: u64,
    #[serde(rename = "return")]
    pub ret: f64,
    pub steps: usize,
    /// Seconds in the planner's decisions.
    pub plan_seconds: f64,
    pub decisions: usize,
    /// Mean over decisions of the plan's predicted return over its horizon, and of the return the
    /// simulator then gave over the same steps (where the episode lasted that long): how far
    /// the model's promises run ahead of the physics.
    pub predicted_return: f64,
    pub realized_return: f64,
    /// The dataset episode: train/ep_NNNNN.npz and its sha256.
    pub file: String,
    pub sha256: String,
}

/// `plan.json`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct PlanRun {
    pub weights: String,
    pub fingerprint: String,
    pub model: String,
    pub task: String,
    pub seed: u64,
    pub settings: PlanSettings,
    pub episodes: Vec<EpisodeResult>,
    pub decisions_per_s: f64,
    /// Sequences the model predicts per decision (samples × iterations).
    pub evaluations_per_decision: usize,
    pub mean_return: f64,
    pub sd_return: f64,
}

/// What `dpwm plan` is asked.
pub struct Request<'a> {
    pub weights: &'a Path,
    pub task: &'a str,
    pub episodes: usize,
    /// Episode `i`'s seed is `seed · 10^6 + i` (environment and planner).
    pub seed: u64,
    pub out: &'a Path,
    pub settings: PlanSettings,
    /// Steps per episode at most (the task's own length otherwise).
    pub max_steps: Option<usize>,
}

/// Runs (or resumes) the episodes of `req`, writing `plan.json` and a dataset into `req.out`.
pub fn run(model: &Model, req: &Request) -> Result<PlanRun> {
    if model.meta.env != req.task {
        bail!(
            "{} is a model of {}, not of {}",
            req.weights.display(),
            model.meta.env,
            req.task
        );
    }
    Planner::new(model, req.settings.clone())?; // refuses bad settings before any work
    std::fs::create_dir_all(req.out)
        .with_context(|| format!("cannot create {}", req.out.display()))?;
    let mut run = PlanRun {
        weights: req.weights.display().to_string(),
        fingerprint: format!("{:016x}", model.fingerprint()),
        model: model.meta.kind.clone(),
        task: req.task.into(),
        seed: req.seed,
        settings: req.settings.clone(),
        episodes: vec![],
        decisions_per_s: 0.0,
        evaluations_per_decision: req.settings.samples * req.settings.iterations,
        mean_return: 0.0,
        sd_return: 0.0,
    };
    run.episodes = resumed(&req.out.join("plan.json"), &run)?;
    let mut env = Env::start(req.task, req.out)?;
    for i in run.episodes.len()..req.episodes {
        let seed = req.seed * 1_000_000 + i as u64;
        let mut settings = req.settings.clone();
        settings.seed = seed;
        let mut planner = Planner::new(model, settings)?;
        let file = format!("train/ep_{i:05}.npz");
        let label = format!("episode {}/{} (seed {seed})", i + 1, req.episodes);
        let result = episode(model, &mut planner, &mut env, seed, &file, req, &label)?;
        run.episodes.push(result);
        summarize(&mut run);
        let splits = json!({"train": run.episodes.iter().map(|e| json!({
            "file": e.file, "seed": e.seed, "steps": e.steps, "sha256": e.sha256, "return": e.ret,
        })).collect::<Vec<_>>(), "eval": []});
        let params = json!({"planner": run.settings, "weights": run.weights, "fingerprint": run.fingerprint});
        env.ask(
            json!({"cmd": "meta", "policy": "dpwm-plan", "policy_params": params,
            "seed": req.seed, "splits": splits}),
        )?;
        write_atomic(
            &req.out.join("plan.json"),
            (serde_json::to_string_pretty(&run)? + "\n").as_bytes(),
        )?;
    }
    summarize(&mut run);
    Ok(run)
}

/// The episodes a previous run of the same request finished (none if there is no `plan.json`);
/// an error if it was another model or other settings.
fn resumed(path: &Path, run: &PlanRun) -> Result<Vec<EpisodeResult>> {
    let Ok(bytes) = std::fs::read(path) else {
        return Ok(vec![]);
    };
    let old: PlanRun = serde_json::from_slice(&bytes)
        .with_context(|| format!("{} does not parse", path.display()))?;
    let same = old.fingerprint == run.fingerprint
        && old.task == run.task
        && old.seed == run.seed
        && old.settings == run.settings;
    match same {
        true => Ok(old.episodes),
        false => bail!(
            "{} holds episodes of another model, task, seed or settings: use another --out",
            path.display()
        ),
    }
}

fn episode(
    model: &Model,
    planner: &mut Planner,
    env: &mut Env,
    seed: u64,
    file: &str,
    req: &Request,
    label: &str,
) -> Result<EpisodeResult> {
    let mut state = floats(&env.ask(json!({"cmd": "reset", "seed": seed}))?["state"])?;
    let (mut rewards, mut promised) = (Vec::new(), Vec::new());
    let (mut plan_seconds, mut decisions) = (0.0, 0);
    let a = model.config().actions().step_len();
    let limit = req.max_steps.unwrap_or(usize::MAX);
    'episode: loop {
        let start = Instant::now();
        let decision = planner.decide(model, &state)?;
        plan_seconds += start.elapsed().as_secs_f64();
        decisions += 1;
        promised.push((rewards.len(), decision.predicted_return as f64));
        for action in decision.actions.chunks(a) {
            let answer = env.ask(json!({"cmd": "step", "action": action}))?;
            state = floats(&answer["state"])?;
            rewards.push(
                answer["reward"]
                    .as_f64()
                    .context("the simulator sent no reward")?,
            );
            if rewards.len() % 100 == 0 {
                eprint!(
                    "\r{label}: step {}, return {:.1}, {:.1} decisions/s   ",
                    rewards.len(),
                    rewards.iter().sum::<f64>(),
                    decisions as f64 / plan_seconds
                );
            }
            if answer["done"].as_bool() == Some(true) || rewards.len() >= limit {
                break 'episode;
            }
        }
    }
    eprintln!();
    let saved = env.ask(json!({"cmd": "save", "file": file}))?;
    let h = planner.settings().horizon;
    let kept: Vec<_> = promised
        .iter()
        .filter(|(t, _)| t + h <= rewards.len())
        .collect();
    let mean = |v: Vec<f64>| v.iter().sum::<f64>() / v.len().max(1) as f64;
    Ok(EpisodeResult {
        seed,
        ret: rewards.iter().sum(),
        steps: rewards.len(),
        plan_seconds,
        decisions,
        predicted_return: mean(kept.iter().map(|(_, p)| *p).collect()),
        realized_return: mean(
            kept.iter()
                .map(|(t, _)| rewards[*t..t + h].iter().sum())
                .collect(),
        ),
        file: file.into(),
        sha256: saved["sha256"].as_str().unwrap_or_default().into(),
    })
}

/// The mean and spread of the returns, and the decision rate, over `run`'s episodes.
pub fn summarize(run: &mut PlanRun) {
    let r: Vec<f64> = run.episodes.iter().map(|e| e.ret).collect();
    let n = r.len().max(1) as f64;
    run.mean_return = r.iter().sum::<f64>() / n;
    run.sd_return = (r.iter().map(|x| (x - run.mean_return).powi(2)).sum::<f64>() / n).sqrt();
    let (d, s) =
        (run.episodes.iter()).fold((0, 0.0), |(d, s), e| (d + e.decisions, s + e.plan_seconds));
    run.decisions_per_s = d as f64 / f64::max(s, 1e-9);
}

fn floats(v: &Value) -> Result<Vec<f32>> {
    let v = v.as_array().context("the simulator sent no state")?;
    v.iter()
        .map(|x| {
            x.as_f64()
                .map(|x| x as f32)
                .context("a state value is not a number")
        })
        .collect()
}

/// The simulator process and its pipes.
struct Env {
    child: Child,
    stdin: ChildStdin,
    stdout: BufReader<ChildStdout>,
}

impl Env {
    fn start(task: &str, out: &Path) -> Result<Self> {
        python::check()?;
        let out: PathBuf = std::path::absolute(out)?;
        let mut cmd = python::collect_command(&["serve", "--task", task], &out)?;
        // One thread for the simulator's numpy: the planner has the core.
        let mut child = (cmd
            .env("OPENBLAS_NUM_THREADS", "1")
            .env("OMP_NUM_THREADS", "1"))
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .context("cannot start the simulator (python -m collect serve)")?;
        let stdin = child.stdin.take().context("no pipe to the simulator")?;
        let stdout = BufReader::new(child.stdout.take().context("no pipe from the simulator")?);
        Ok(Self {
            child,
            stdin,
            stdout,
        })
    }

    /// One request, one answer; the simulator's own error as an error.
    fn ask(&mut self, request: Value) -> Result<Value> {
        writeln!(self.stdin, "{request}").context("the simulator is gone")?;
        let mut line = String::new();
        self.stdout.read_line(&mut line)?;
        if line.is_empty() {
            let status = self.child.wait()?;
            bail!("the simulator exited ({status}); its message is above");
        }
        let answer: Value = serde_json::from_str(&line)
            .with_context(|| format!("the simulator's answer does not parse: {line}"))?;
        match answer.get("error").and_then(|e| e.as_str()) {
            Some(e) => bail!("the simulator: {e}"),
            None => Ok(answer),
        }
    }
}

impl Drop for Env {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}
