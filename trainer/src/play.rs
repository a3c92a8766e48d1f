//! Play as the demo page runs it (`dpwm play`): from several held-out start frames, a script of
//! actions played into the model ([`Script`]: the episode's own recorded actions, a person's
//! keys held up and down in turn, or a player chasing the imagined ball), re-anchored on its own
//! last frames by the page's [`Rule`]; at a few times `t`, which of Pong's objects the imagined frame still shows
//! (`dpwm::objects::locate`). No truth is compared: the question is whether play stays Pong.

use std::path::{Path, PathBuf};

use anyhow::{Result, bail, ensure};
use burn::tensor::Device;
use dpwm::objects::{Objects, chase, in_flight, locate, locate_bytes, snap};
use dpwm::{Model, Numerics, ObsSpace};
use serde::Serialize;

use crate::checkpoint::write_atomic;
use crate::data::{Dataset, Frames};
use crate::episode::write_pictures;
use crate::play_count::{Steps, Tally, paddle};

/// `dpwm play`'s arguments.
#[derive(Debug, clap::Args)]
pub struct PlayArgs {
    #[arg(long)]
    pub weights: PathBuf,
    #[arg(long)]
    pub data: PathBuf,
    /// Start frames, spread over the evaluation episodes.
    #[arg(long, default_value_t = 16)]
    pub starts: usize,
    #[arg(long, default_value_t = 400)]
    pub steps: usize,
    /// Re-anchor every N steps (the page's default: 64).
    #[arg(long, default_value_t = 64)]
    pub every: usize,
    /// Re-anchor early, after N steps, where the last two imagined frames show the ball in
    /// flight (the page's play: 16); 0: never early.
    #[arg(long, default_value_t = 0)]
    pub early: usize,
    /// Draw the predicted ball whole from this presence on (`model.ball_sharp`; the page's
    /// play: 0.3); 0: as the weights say.
    #[arg(long)]
    pub ball_sharp: Option<f32>,
    /// Re-anchor on the last frames snapped to Pong's colours where an object's weight exceeds
    /// this (`dpwm::objects::snap`: the objects whole, fainter smears gone) rather than as drawn.
    #[arg(long)]
    pub snap: Option<f32>,
    #[arg(long, value_enum, default_value = "recorded")]
    pub script: Script,
    /// The times at which the objects are counted.
    #[arg(long, value_delimiter = ',', default_value = "100,200,400")]
    pub at: Vec<usize>,
    /// Where to write play.json.
    #[arg(long)]
    pub out: PathBuf,
    /// Also a PNG: the first start's frames at each t, right, beside the recorded episode's.
    #[arg(long)]
    pub pictures: Option<PathBuf>,
    /// exact (the page's numerics), or fast.
    #[arg(long, default_value = "exact")]
    pub numerics: Numerics,
}

/// `dpwm play`: loads the model and the data, plays, writes `args.out`.
pub fn command(args: &PlayArgs) -> Result<Play> {
    let mut model = Model::load(&args.weights, &Device::flex())?;
    model.set_numerics(args.numerics)?;
    if let Some(sharp) = args.ball_sharp {
        model.set_ball_sharp(sharp)?;
    }
    let data = Dataset::load(&args.data)?;
    let rule = Rule {
        every: args.every,
        early: args.early,
        snap: args.snap,
    };
    let play = play(
        &model,
        &data,
        (args.starts, args.steps),
        rule,
        args.script,
        &args.at,
        args.pictures.as_deref(),
    )?;
    play.write(&args.out)?;
    Ok(play)
}

/// The actions played.
#[derive(Clone, Copy, Debug, Serialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum Script {
    /// The evaluation episode's own actions from the start frame on (the chase-ball heuristic).
    Recorded,
    /// Up (ALE action 2) for 40 steps, then down (3) for 40, and so on: keys held in turn.
    UpDown,
    /// Up held throughout.
    Up,
    /// The agent's paddle sent after the ball each imagined frame shows (`dpwm::objects::chase`,
    /// the datasets' player; the page's "autoplay" and the browser test's play).
    Chase,
}

impl Script {
    /// The action at step `t`, the recorded one `recorded`, the last frame's objects `last`.
    fn action(self, t: usize, recorded: f32, last: &dpwm::objects::Places) -> f32 {
        match self {
            Script::Recorded => recorded,
            Script::UpDown => [2.0, 3.0][(t / 40) % 2],
            Script::Up => 2.0,
            Script::Chase => chase(last) as f32,
        }
    }
}

/// When play re-anchors on its own last frames: every `every` steps, and with `early > 0`
/// already after `early` steps where the last two frames show the ball in flight
/// (`dpwm::objects::in_flight`: away from the walls, so that they give its velocity); with
/// `snap`, on those frames snapped to Pong's colours (`dpwm::objects::snap`).
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Rule {
    pub every: usize,
    pub early: usize,
    pub snap: Option<f32>,
}

/// `recorded.len()` frames of play from `start` (the model's input frames, RGB), re-anchored on
/// its own last frames by `rule`, each action `script`'s from the frame before it, one step at a
/// time as the page plays.
fn played(
    model: &Model,
    start: &[u8],
    (script, recorded): (Script, &[f32]),
    rule: Rule,
    height: usize,
    width: usize,
) -> Result<Vec<u8>> {
    let (rgb, rgba) = (height * width * 3, height * width * 4);
    let mut seen = start.to_vec();
    let (mut pred, mut actions) = (vec![], vec![]);
    let mut s = model.encode(&model.observation(dpwm::Observation::U8(start))?)?;
    for (t, &a) in recorded.iter().enumerate() {
        let n = seen.len();
        // The last frame's objects, located once: the early rule and the script read them.
        let last = locate_bytes(&seen[n - rgb..], height, width)?;
        let early = rule.early > 0
            && actions.len() >= rule.early
            && in_flight(&last, height)
            && in_flight(
                &locate_bytes(&seen[n - 2 * rgb..n - rgb], height, width)?,
                height,
            );
        if t > 0 && (actions.len() >= rule.every.max(1) || early) {
            let anchor = match rule.snap {
                Some(at) => snap(&seen[n - start.len()..], width, at),
                None => seen[n - start.len()..].to_vec(),
            };
            s = model.encode(&model.observation(dpwm::Observation::U8(&anchor))?)?;
            actions.clear();
        }
        actions.push(script.action(t, a, &last));
        let frame = model.frames_rgba(&model.predict_encoded(&s, &[&actions])?)?;
        seen.extend(frame.chunks_exact(4).flat_map(|p| [p[0], p[1], p[2]]));
        pred.extend_from_slice(&frame[..rgba]);
    }
    Ok(pred)
}

/// `play.json`: per time `t`, the share of starts whose imagined frame shows each object.
#[derive(Debug, Serialize)]
pub struct Play {
    pub script: Script,
    pub rule: Rule,
    /// How the model draws its ball (`model.ball_sharp`, `--ball-sharp`; 0: as trained).
    pub ball_sharp: f32,
    pub starts: Vec<(usize, usize)>,
    pub at: Vec<Found>,
    /// Per start, the most steps in a row at which the imagined ball was found in a new place,
    /// counted as the page counts it (its "moving for N steps"; issue 42's bar is 100).
    pub longest_moving: Vec<usize>,
    /// Per start, the most moves in a row along one row of pixels (a flat ball): true Pong's
    /// ball keeps its row for one crossing of the court at most (29–30 steps in the held-out
    /// episodes), so a long streak of these is a ball bouncing between the paddles flat.
    pub longest_flat: Vec<usize>,
    /// Over every step of every start, not only at the `at` times.
    pub over_steps: Steps,
    /// The same of the recorded episodes' own frames at those steps: true Pong.
    pub recorded_over_steps: Steps,
}

/// At step `t`, the shares (of the starts) with the agent's paddle, the opponent's, both (a
/// paddle drawn as one: 4 to 24 rows over weight ½, a true one has 16; a smear does not count),
/// and the ball; and with the ball at every step of `t − 9 ..= t` in a different place each step
/// (`ball_moving`: a ball that moves, not one left drawn).
#[derive(Clone, Debug, Serialize)]
pub struct Found {
    pub t: usize,
    pub agent: f64,
    pub opponent: f64,
    pub both_paddles: f64,
    pub ball: f64,
    pub ball_moving: f64,
}

/// Plays `steps` steps from `n` start frames spread over the evaluation episodes and reports
/// the objects at `ts`; with `pictures`, a PNG of the first start's frames at `ts` beside the
/// recorded episode's.
pub fn play(
    model: &Model,
    data: &Dataset,
    (n, steps): (usize, usize),
    rule: Rule,
    script: Script,
    ts: &[usize],
    pictures: Option<&Path>,
) -> Result<Play> {
    let ObsSpace::Pixels { height, width, .. } = data.obs_space else {
        bail!("dpwm play plays frames: {} has states", data.dir.display());
    };
    data.check_fits(model.config(), "the model's config")?;
    ensure!(
        n >= 1 && !data.eval.is_empty(),
        "dpwm play needs --starts ≥ 1 and evaluation episodes"
    );
    ensure!(
        ts.iter().all(|&t| (10..=steps).contains(&t)),
        "--at: each t in 10..={steps}"
    );
    let frame = height * width * 3;
    let before = model.config().frames() - 1;
    let per_episode = n.div_ceil(data.eval.len());
    let mut starts = vec![];
    let mut found: Vec<[usize; 5]> = vec![[0; 5]; ts.len()];
    let (mut longest, mut flats) = (vec![], vec![]);
    let (mut every, mut truth) = (Tally::default(), Tally::default());
    for i in 0..n {
        let ep = &data.eval[i % data.eval.len()];
        ensure!(
            ep.steps > steps + before,
            "evaluation episodes must be longer than {steps} steps"
        );
        let span = ep.steps - steps - before;
        let start = before + (i / data.eval.len()) * span / per_episode;
        let Frames::U8(all) = &ep.obs else {
            bail!("frames must be stored as bytes")
        };
        let input = &all[(start - before) * frame..(start + 1) * frame];
        let recorded = &ep.actions[start..start + steps];
        let pred = played(model, input, (script, recorded), rule, height, width)?;
        if let (Some(path), 0) = (pictures, i) {
            let truth = |t: usize| &all[(start + t) * frame..(start + t + 1) * frame];
            write_pictures(path, ts, truth, &pred, height, width)?;
        }
        // The imagined frames' objects, `seen[t − 1]` at step `t`.
        let seen: Vec<Objects> = pred
            .chunks_exact(height * width * 4)
            .map(|rgba| {
                let rgb: Vec<u8> = rgba
                    .chunks_exact(4)
                    .flat_map(|p| [p[0], p[1], p[2]])
                    .collect();
                locate(&rgb, width)
            })
            .collect();
        let objects = |t: usize| &seen[t - 1];
        let mut last = locate(&input[input.len() - frame..], width).ball;
        let (mut run, mut best, mut level, mut flat) = (0, 0, 0, 0);
        for o in &seen {
            let now = o.ball;
            run = match (now, last) {
                (Some(a), Some(b)) if a != b => run + 1,
                _ => 0,
            };
            // A move along one row: true Pong's ball keeps its row for one crossing at most.
            level = match (now, last) {
                (Some(a), Some(b)) if a.0 == b.0 && a.1 != b.1 => level + 1,
                _ => 0,
            };
            every.count(o, last, height);
            (best, flat, last) = (best.max(run), flat.max(level), now);
        }
        let recorded = |t: usize| locate(&all[(start + t) * frame..(start + t + 1) * frame], width);
        let mut before = recorded(0).ball;
        for t in 1..=steps {
            let o = recorded(t);
            truth.count(&o, before, height);
            before = o.ball;
        }
        longest.push(best);
        flats.push(flat);
        for (f, &t) in found.iter_mut().zip(ts) {
            let o = objects(t);
            let (agent, opponent) = (paddle(&o.agent), paddle(&o.opponent));
            let balls: Vec<_> = (t - 9..=t).map(|u| objects(u).ball).collect();
            let moving =
                balls.iter().all(Option::is_some) && balls.windows(2).all(|w| w[0] != w[1]);
            let hits = [agent, opponent, agent && opponent, o.ball.is_some(), moving];
            for (c, hit) in f.iter_mut().zip(hits) {
                *c += hit as usize;
            }
        }
        starts.push((i % data.eval.len(), start));
    }
    let share = |c: usize| c as f64 / n as f64;
    let at = found
        .iter()
        .zip(ts)
        .map(|(f, &t)| Found {
            t,
            agent: share(f[0]),
            opponent: share(f[1]),
            both_paddles: share(f[2]),
            ball: share(f[3]),
            ball_moving: share(f[4]),
        })
        .collect();
    Ok(Play {
        script,
        rule,
        ball_sharp: match model.config() {
            dpwm::ModelConfig::Dpwm(c) => c.ball_sharp,
            _ => 0.0,
        },
        starts,
        at,
        longest_moving: longest,
        longest_flat: flats,
        over_steps: every.shares(),
        recorded_over_steps: truth.shares(),
    })
}

impl Play {
    /// The markdown table the command prints.
    pub fn table(&self) -> String {
        let mut s = String::from(
            "| t | agent | opponent | both paddles | ball | ball moving (10 steps) |\n|---:|---:|---:|---:|---:|---:|\n",
        );
        let pct = |v: f64| format!("{:.0} %", 100.0 * v);
        for f in &self.at {
            s += &format!(
                "| {} | {} | {} | {} | {} | {} |\n",
                f.t,
                pct(f.agent),
                pct(f.opponent),
                pct(f.both_paddles),
                pct(f.ball),
                pct(f.ball_moving)
            );
        }
        let sorted = |v: &[usize]| {
            let mut v = v.to_vec();
            v.sort_unstable();
            v
        };
        let (l, f) = (sorted(&self.longest_moving), sorted(&self.longest_flat));
        let reached = l.iter().filter(|&&n| n >= 100).count();
        s += &format!(
            "\nThe ball moving, most steps in a row: median {} over {} starts, largest {}; 100 or more in {reached}. Along one row (flat): median {}, largest {}.\n",
            l[l.len() / 2],
            l.len(),
            l[l.len() - 1],
            f[f.len() / 2],
            f[f.len() - 1]
        );
        for (what, o) in [
            ("imagined", &self.over_steps),
            ("recorded", &self.recorded_over_steps),
        ] {
            s += &format!(
                "Over every step, {what}: both paddles {}, the ball {} (moving as Pong's {}); the opponent in {} of the steps with the ball, {} without.\n",
                pct(o.both_paddles),
                pct(o.ball),
                pct(o.ball_as_pong),
                pct(o.opponent_with_ball),
                pct(o.opponent_without_ball)
            );
        }
        s
    }

    pub fn write(&self, path: &Path) -> Result<()> {
        write_atomic(path, &serde_json::to_vec_pretty(self)?)
    }
}
