//! `dpwm`: collect data, train, evaluate and compare world models (see the README).

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result, bail};
use burn::tensor::Device;
use clap::{Parser, Subcommand};
use dpwm::{Model, Numerics};
use dpwm_trainer::config::RunConfig;
use dpwm_trainer::data::Dataset;
use dpwm_trainer::say;
use dpwm_trainer::{backend, eval, python, report, repro, train};

#[derive(Parser)]
#[command(
    name = "dpwm",
    version,
    about = "Direct Prediction World Models: collect, train, evaluate, report"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run the Python collectors: `dpwm collect dmc --task cheetah-run --policy random --episodes 100 --out DIR`.
    Collect {
        #[arg(trailing_var_arg = true, allow_hyphen_values = true, required = true)]
        args: Vec<String>,
    },
    /// Load and check a dataset directory; print its summary.
    Data { dir: PathBuf },
    /// Train one model from a TOML config (then evaluate it on the dataset's evaluation split).
    Train {
        #[arg(long)]
        config: PathBuf,
        /// Run directory (default: runs/NAME, NAME from the config).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Continue from the run directory's last checkpoint.
        #[arg(long)]
        resume: bool,
        /// Compute backend: flex (default), or ndarray / wgpu / cuda when built with that feature.
        #[arg(long, default_value = "flex")]
        backend: String,
        /// Training seed instead of the config's `[train] seed` (init, windows, K, dropout); the
        /// run's name gets `-seedN`.
        #[arg(long)]
        seed: Option<u64>,
    },
    /// Endpoint MSE of a weights file on a dataset's evaluation split.
    Eval {
        #[arg(long)]
        weights: PathBuf,
        #[arg(long)]
        data: PathBuf,
        #[arg(long, value_delimiter = ',', default_value = "1,16,100,200")]
        horizons: Vec<usize>,
        #[arg(long, default_value_t = 256)]
        windows: usize,
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Where to write eval.json (default: beside the weights).
        #[arg(long)]
        out: Option<PathBuf>,
        /// The model's name in tables (default: the run directory's name).
        #[arg(long)]
        name: Option<String>,
        /// fast, or exact: the bits the npm package computes (docs/numerics.md).
        #[arg(long, default_value = "fast")]
        numerics: Numerics,
        /// Compute backend: flex (default), or ndarray / wgpu / cuda when built with that feature.
        #[arg(long, default_value = "flex")]
        backend: String,
    },
    /// Export a held-out episode slice for the browser demo: frames, actions, native MSE per t.
    Episode {
        #[arg(long)]
        weights: PathBuf,
        #[arg(long)]
        data: PathBuf,
        /// Index of the evaluation episode.
        #[arg(long, default_value_t = 0)]
        episode: usize,
        #[arg(long, default_value_t = 0)]
        start: usize,
        #[arg(long, default_value_t = 400)]
        steps: usize,
        /// Also predict the slice re-anchored every N steps, for each N given (e.g. 4,16,64).
        #[arg(long, value_delimiter = ',')]
        reanchor: Vec<usize>,
        /// Also write a PNG of truth beside prediction at t = 1, 16 and 100.
        #[arg(long)]
        pictures: Option<PathBuf>,
        #[arg(long, default_value = "www/assets")]
        out: PathBuf,
        /// exact (the page's numerics, so that it reproduces these scores bit for bit), or fast.
        #[arg(long, default_value = "exact")]
        numerics: Numerics,
    },
    /// Play as the demo page runs it: from held-out start frames, a script of actions played
    /// into the model, re-anchored on its own frames; which objects the frames still show.
    Play(dpwm_trainer::play::PlayArgs),
    /// MPC in the real simulator: the planner (MPPI over the model) chooses every action;
    /// writes DIR/plan.json and the episodes as a dataset (docs/planning.md).
    Plan {
        #[arg(long)]
        weights: PathBuf,
        /// cheetah-run, hopper-hop or walker-run (the model's own task).
        #[arg(long)]
        task: String,
        #[arg(long, default_value_t = 5)]
        episodes: usize,
        /// Episode i's seed is SEED·10^6 + i.
        #[arg(long, default_value_t = 0)]
        seed: u64,
        #[arg(long)]
        out: PathBuf,
        /// Steps per episode at most (default: the task's 1000).
        #[arg(long)]
        max_steps: Option<usize>,
        #[command(flatten)]
        settings: dpwm_trainer::plan::PlanArgs,
    },
    /// The model-based RL rounds (scripts/mbrl.sh) as one table and one plot, with other
    /// `dpwm plan` runs and references beside them.
    PlanReport {
        /// Run directories of scripts/mbrl.sh.
        #[arg(long, num_args = 1.., required = true)]
        runs: Vec<PathBuf>,
        /// NAME=DIR: a `dpwm plan` output directory, a row of its own.
        #[arg(long, num_args = 0..)]
        eval: Vec<String>,
        /// NAME=RETURN: a dashed line of the plot (e.g. random actions, MPPI over the simulator).
        #[arg(long, num_args = 0..)]
        reference: Vec<String>,
        /// Stem of STEM.md / STEM.png / STEM.svg.
        #[arg(long)]
        out: PathBuf,
    },
    /// The planner's reward function on a dataset's true states against its recorded rewards.
    Reward {
        #[arg(long)]
        data: PathBuf,
        /// train or eval.
        #[arg(long, default_value = "eval")]
        split: String,
    },
    /// One Markdown table and one plot for several runs.
    Report {
        #[arg(required = true)]
        runs: Vec<PathBuf>,
        #[arg(long, value_delimiter = ',', default_value = "1,16,100,200")]
        horizons: Vec<usize>,
        /// Stem of report.md / report.png / report.svg (default: the first run's parent).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// The train-and-evaluate job in minutes: collect cheetah-run, train DPWM (paper and CPU
    /// recipe), one-step, ADM and MoSim, compare (the full study: scripts/repro-dmc.sh).
    Repro {
        #[arg(long, default_value = "runs/quick")]
        out: PathBuf,
    },
}

/// Every failure is one line on stderr naming the problem (clap's usage text and anyhow's chain
/// of causes folded into it) and exit status 1; `--help` and `--version` print as usual.
fn main() -> ExitCode {
    dpwm_trainer::memory::keep_freed_memory();
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) if !e.use_stderr() => e.exit(),
        Err(e) if e.kind() == clap::error::ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand => {
            eprintln!(
                "error: dpwm needs a subcommand: collect, data, train, eval, plan, play, episode, report or repro (see dpwm --help)"
            );
            return ExitCode::FAILURE;
        }
        Err(e) => {
            let text = e.render().to_string();
            let problem = text.split("\n\nUsage:").next().unwrap_or(&text);
            let problem = problem.replace("For more information, try '--help'.", "");
            eprintln!("{} (see dpwm --help)", one_line(&problem));
            return ExitCode::FAILURE;
        }
    };
    match run(cli.command) {
        Ok(()) => ExitCode::SUCCESS,
        // `dpwm … | head`: the reader has what it wanted.
        Err(e) if e.chain().any(|c| c.is::<dpwm_trainer::stdout::Closed>()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", one_line(&format!("{e:#}")));
            ExitCode::FAILURE
        }
    }
}

/// Largest `--seed` of `dpwm plan`: episode seeds `seed · 10^6 + i` fit the simulators' 32 bits.
const MAX_SEED: u64 = (u32::MAX as u64 - 1_000_000) / 1_000_000;

/// Longest re-anchoring period `dpwm episode` takes.
const MAX_ANCHOR: usize = 128;

/// `text` with its lines joined by single spaces.
fn one_line(text: &str) -> String {
    text.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// Horizons each in `1..=MAX_HORIZON`.
fn check_horizons(horizons: &[usize]) -> Result<()> {
    match horizons.iter().find(|&&k| k == 0 || k > dpwm::MAX_HORIZON) {
        Some(k) => bail!("--horizons: {k} is outside 1..={}", dpwm::MAX_HORIZON),
        None => Ok(()),
    }
}

/// Horizons as [`check_horizons`], and a positive window count.
fn check_eval_args(horizons: &[usize], windows: usize) -> Result<()> {
    check_horizons(horizons)?;
    if !(1..=1_000_000).contains(&windows) {
        bail!("--windows: {windows} is outside 1..=1000000");
    }
    Ok(())
}

fn run(command: Command) -> Result<()> {
    match command {
        Command::Collect { args } => {
            python::check()?;
            let out_at = args
                .iter()
                .position(|a| a == "--out")
                .context("collect needs --out DIR")?;
            let out = PathBuf::from(args.get(out_at + 1).context("--out needs a directory")?);
            let rest: Vec<&str> = args
                .iter()
                .enumerate()
                .filter(|(i, _)| *i != out_at && *i != out_at + 1)
                .map(|(_, a)| a.as_str())
                .collect();
            let status = python::collect_command(&rest, &out)?.status()?;
            match (status.success(), status.code()) {
                (true, _) => {}
                // The collector said what failed, in one line of its own.
                (false, Some(code)) => std::process::exit(code),
                (false, None) => bail!("the collector was killed ({status})"),
            }
        }
        Command::Train {
            config,
            out,
            resume,
            backend: name,
            seed,
        } => {
            let mut c = RunConfig::from_file(&config)?;
            if let Some(seed) = seed {
                c.train.seed = seed;
                c.name = format!("{}-seed{seed}", c.name);
            }
            let data = Dataset::load(&c.data)?;
            let dir = out.unwrap_or_else(|| Path::new("runs").join(&c.name));
            let run = train::train_and_evaluate(&c, &data, &dir, &backend::device(&name)?, resume)?;
            let (table, seconds) = (run.table, run.seconds);
            say!("{table}")?;
            say!(
                "trained in {seconds:.0} s; weights, metrics, eval.json/md/png in {}",
                dir.display()
            )?;
        }
        Command::Episode {
            weights,
            data,
            episode,
            start,
            steps,
            reanchor,
            pictures,
            out,
            numerics,
        } => {
            if let Some(n) = reanchor.iter().find(|&&n| !(1..=MAX_ANCHOR).contains(&n)) {
                bail!("--reanchor: {n} is outside 1..={MAX_ANCHOR}");
            }
            let mut model = Model::load(&weights, &Device::flex())?;
            model.set_numerics(numerics)?;
            let data = Dataset::load(&data)?;
            let request = dpwm_trainer::episode::Slice {
                episode,
                start,
                steps,
                reanchor: &reanchor,
                pictures: pictures.as_deref(),
            };
            let slice = dpwm_trainer::episode::export(&model, &data, &request, &out)?;
            say!("{}", slice.table())?;
            say!("wrote {}/episode.json and frames.rgb.gz", out.display())?;
        }
        Command::Play(args) => {
            if !(1..=MAX_ANCHOR).contains(&args.every) {
                bail!("--every: {} is outside 1..={MAX_ANCHOR}", args.every);
            }
            let play = dpwm_trainer::play::command(&args)?;
            say!("{}", play.table())?;
            say!("wrote {}", args.out.display())?;
        }
        Command::Eval {
            weights,
            data,
            horizons,
            windows,
            seed,
            out,
            name,
            numerics,
            backend,
        } => {
            check_eval_args(&horizons, windows)?;
            let mut model = Model::load(&weights, &backend::device(&backend)?)?;
            model.set_numerics(numerics)?;
            let data = Dataset::load(&data)?;
            data.check_fits(model.config(), &format!("{}: config", weights.display()))?;
            let c = dpwm_trainer::config::EvalConfig {
                windows,
                seed,
                ..Default::default()
            };
            let dir_name = std::path::absolute(&weights)?
                .parent()
                .and_then(|d| d.file_name())
                .map(|s| s.to_string_lossy().to_string());
            let name = name.or(dir_name).unwrap_or_else(|| "model".into());
            let result = eval::evaluate(&model, &name, &data, &horizons, &c)?;
            let dir =
                out.unwrap_or_else(|| weights.parent().unwrap_or(Path::new(".")).to_path_buf());
            std::fs::create_dir_all(&dir)?;
            say!("{}", report::write_run(&dir, &result, &horizons)?)?;
        }
        Command::Report {
            runs,
            horizons,
            out,
        } => {
            check_horizons(&horizons)?;
            let results = report::load(&runs)?;
            let stem =
                out.unwrap_or_else(|| runs[0].parent().unwrap_or(Path::new(".")).join("report"));
            let md = report::write_report(&results, &horizons, &stem)?;
            say!("{md}\nplot: {}", stem.with_extension("png").display())?;
        }
        Command::Data { dir } => {
            let d = Dataset::load(&dir)?;
            let steps =
                |eps: &[dpwm_trainer::data::Episode]| eps.iter().map(|e| e.steps).sum::<usize>();
            say!("{}: {} ({})", dir.display(), d.meta.env, d.hash)?;
            say!(
                "observations {:?}, actions {:?}",
                d.obs_space,
                d.action_space
            )?;
            say!(
                "train: {} episodes, {} steps; eval: {} episodes, {} steps",
                d.train.len(),
                steps(&d.train),
                d.eval.len(),
                steps(&d.eval)
            )?;
            if let Some(n) = d.normalizer()? {
                say!(
                    "state mean {:?}
state std  {:?}",
                    n.mean,
                    n.std
                )?;
            }
        }
        Command::Repro { out } => repro::run(&out)?,
        Command::PlanReport {
            runs,
            eval,
            reference,
            out,
        } => say!(
            "{}",
            dpwm_trainer::plan_report::run(&runs, &eval, &reference, &out)?
        )?,
        Command::Reward { data, split } => {
            say!("{}", dpwm_trainer::reward_check::run(&data, &split)?)?
        }
        Command::Plan {
            weights,
            task,
            episodes,
            seed,
            out,
            max_steps,
            settings,
        } => {
            if !(1..=100_000).contains(&episodes) {
                bail!("--episodes: {episodes} is outside 1..=100000");
            }
            if seed > MAX_SEED {
                bail!(
                    "--seed: {seed} is outside 0..={MAX_SEED} (episode seeds SEED·10^6 + i are 32-bit)"
                );
            }
            let model = Model::load(&weights, &Device::flex())?;
            let request = dpwm_trainer::plan::Request {
                weights: &weights,
                task: &task,
                episodes,
                seed,
                out: &out,
                settings: settings.settings(seed),
                max_steps,
            };
            let run = dpwm_trainer::plan::run(&model, &request)?;
            for e in &run.episodes {
                say!("seed {}: return {:.1} in {} steps", e.seed, e.ret, e.steps)?;
            }
            say!(
                "mean return {:.1} ± {:.1} over {} episodes; {:.1} decisions/s; {}/plan.json",
                run.mean_return,
                run.sd_return,
                run.episodes.len(),
                run.decisions_per_s,
                out.display()
            )?;
        }
    }
    Ok(())
}
