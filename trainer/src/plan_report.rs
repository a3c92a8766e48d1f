//! `dpwm plan-report`: the model-based RL rounds of `scripts/mbrl.sh` as one Markdown table and
//! one plot (return against the environment steps the planning model was trained on), with
//! standalone `dpwm plan` runs (e.g. the final models on unseen seeds) and the references
//! (random actions, MPPI over the true simulator) as rows of their own. It reads only the runs'
//! `random/meta.json` and `rR/plan*/plan.json`, the files docs/results/planning/ keeps.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use plotters::prelude::*;

use crate::plan::PlanRun;
use crate::report::register_font;

/// One line of the plot: the rounds of one run directory of `scripts/mbrl.sh`.
pub struct Rounds {
    pub name: String,
    /// `(environment steps trained on, plan.json)` per round.
    pub rounds: Vec<(usize, PlanRun)>,
}

fn read_plan(dir: &Path) -> Result<PlanRun> {
    let path = dir.join("plan.json");
    let bytes = std::fs::read(&path).with_context(|| format!("cannot read {}", path.display()))?;
    serde_json::from_slice(&bytes).with_context(|| format!("{} does not parse", path.display()))
}

/// Steps in a dataset's training split (its `meta.json`).
fn train_steps(dir: &Path) -> Result<usize> {
    let path = dir.join("meta.json");
    let meta: serde_json::Value = serde_json::from_slice(
        &std::fs::read(&path).with_context(|| format!("cannot read {}", path.display()))?,
    )?;
    let eps = meta["splits"]["train"]
        .as_array()
        .context("meta.json lists no training split")?;
    Ok(eps.iter().filter_map(|e| e["steps"].as_u64()).sum::<u64>() as usize)
}

/// A round's `plan.json`s (`rR/plan`, and `rR/plan-J` of its other planners) as one.
fn read_round(round: &Path) -> Result<PlanRun> {
    let mut run = read_plan(&round.join("plan"))?;
    for j in 1.. {
        let dir = round.join(format!("plan-{j}"));
        if !dir.join("plan.json").exists() {
            break;
        }
        run.episodes.extend(read_plan(&dir)?.episodes);
    }
    crate::plan::summarize(&mut run);
    Ok(run)
}

/// The rounds of `dir` (`r1/plan`, `r2/plan`, … as far as they have episodes), each with the
/// environment steps its planning model was trained on: the random episodes' (`random/meta.json`)
/// and those of the rounds before it.
pub fn load_rounds(dir: &Path) -> Result<Rounds> {
    let mut rounds: Vec<(usize, PlanRun)> = vec![];
    let mut steps = train_steps(&dir.join("random"))?;
    for r in 1.. {
        let round = dir.join(format!("r{r}"));
        if !round.join("plan/plan.json").exists() {
            break;
        }
        let run = read_round(&round)?;
        let planned: usize = run.episodes.iter().map(|e| e.steps).sum();
        rounds.push((steps, run));
        steps += planned;
    }
    if rounds.is_empty() {
        bail!(
            "{}: no round has planned yet (no r1/plan/plan.json)",
            dir.display()
        );
    }
    let name = dir
        .file_name()
        .map(|n| n.to_string_lossy().to_string())
        .unwrap_or_default();
    Ok(Rounds { name, rounds })
}

/// `name | steps | return | decisions/s | predicted | realized` rows.
fn row(name: &str, steps: &str, p: &PlanRun) -> String {
    let (pred, real) = p.episodes.iter().fold((0.0, 0.0), |(a, b), e| {
        (a + e.predicted_return, b + e.realized_return)
    });
    let n = p.episodes.len().max(1) as f64;
    format!(
        "| {name} | {steps} | {:.1} ± {:.1} ({}) | {:.1} | {:.2} / {:.2} |\n",
        p.mean_return,
        p.sd_return,
        p.episodes.len(),
        p.decisions_per_s,
        pred / n,
        real / n
    )
}

/// The Markdown table of `runs` and the `evals` (`(name, dir of plan.json)`).
pub fn table(runs: &[Rounds], evals: &[(String, PathBuf)]) -> Result<String> {
    let mut s = String::from(
        "| model | env. steps trained on | return (mean ± sd, episodes) | decisions/s | predicted / realized return over H |\n|---|---:|---:|---:|---:|\n",
    );
    for run in runs {
        for (steps, p) in &run.rounds {
            s += &row(&run.name, &steps.to_string(), p);
        }
    }
    for (name, dir) in evals {
        s += &row(name, "", &read_plan(dir)?);
    }
    Ok(s)
}

/// `stem.png` and `stem.svg`: mean return (± sd bars) against environment steps, one line per
/// run, the references dashed.
pub fn plot(runs: &[Rounds], references: &[(String, f64)], stem: &Path) -> Result<()> {
    register_font()?;
    let (png, svg) = (stem.with_extension("png"), stem.with_extension("svg"));
    draw(
        BitMapBackend::new(&png, (900, 560)).into_drawing_area(),
        runs,
        references,
    )?;
    draw(
        SVGBackend::new(&svg, (900, 560)).into_drawing_area(),
        runs,
        references,
    )
}

fn draw<DB: DrawingBackend>(
    area: DrawingArea<DB, plotters::coord::Shift>,
    runs: &[Rounds],
    references: &[(String, f64)],
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let e = |e| anyhow::anyhow!("{e:?}");
    let points = |r: &Rounds| -> Vec<(f64, f64, f64)> {
        (r.rounds.iter())
            .map(|(s, p)| (*s as f64, p.mean_return, p.sd_return))
            .collect()
    };
    let all: Vec<(f64, f64, f64)> = runs.iter().flat_map(points).collect();
    let x_max = all.iter().map(|p| p.0).fold(1.0, f64::max) * 1.05;
    let y_max = (all.iter().map(|p| p.1 + p.2))
        .chain(references.iter().map(|r| r.1))
        .fold(10.0, f64::max)
        * 1.1;
    area.fill(&WHITE).map_err(e)?;
    let task = runs
        .first()
        .and_then(|r| r.rounds.first())
        .map(|r| r.1.task.clone());
    let mut chart = ChartBuilder::on(&area)
        .caption(
            format!(
                "{}: MPC return vs environment steps",
                task.unwrap_or_default()
            ),
            ("sans-serif", 22),
        )
        .margin(16)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(0f64..x_max, 0f64..y_max)
        .map_err(e)?;
    (chart.configure_mesh())
        .x_desc("environment steps the planning model was trained on")
        .y_desc("episode return")
        .x_label_formatter(&|x| format!("{:.0}k", x / 1000.0))
        .draw()
        .map_err(e)?;
    for (i, run) in runs.iter().enumerate() {
        let color = Palette99::pick(i).to_rgba();
        let pts = points(run);
        chart
            .draw_series(LineSeries::new(
                pts.iter().map(|p| (p.0, p.1)),
                color.stroke_width(2),
            ))
            .map_err(e)?
            .label(run.name.clone())
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
            });
        let bars = pts.iter().map(|&(x, m, s)| {
            ErrorBar::new_vertical(x, (m - s).max(0.0), m, m + s, color.filled(), 6)
        });
        chart.draw_series(bars).map_err(e)?;
    }
    for (i, (name, value)) in references.iter().enumerate() {
        let color = RGBColor(90, 90, 90).mix(if i == 0 { 0.5 } else { 0.9 });
        let line = vec![(0.0, *value), (x_max, *value)];
        chart
            .draw_series(DashedLineSeries::new(line, 6, 4, color.stroke_width(2)))
            .map_err(e)?
            .label(format!("{name} (reference)"))
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
            });
    }
    (chart.configure_series_labels())
        .position(SeriesLabelPosition::UpperLeft)
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(e)?;
    area.present().map_err(e)?;
    Ok(())
}

/// `dpwm plan-report`: `runs` (run directories), `evals` (`NAME=DIR`), `references`
/// (`NAME=RETURN`) into `out.md`, `out.png` and `out.svg`; returns the table.
pub fn run(
    runs: &[PathBuf],
    evals: &[String],
    references: &[String],
    out: &Path,
) -> Result<String> {
    let pair = |s: &String| -> Result<(String, String)> {
        let (a, b) = s
            .split_once('=')
            .with_context(|| format!("'{s}' is not NAME=VALUE"))?;
        Ok((a.to_string(), b.to_string()))
    };
    let evals: Vec<(String, PathBuf)> = (evals.iter().map(pair))
        .map(|p| p.map(|(a, b)| (a, PathBuf::from(b))))
        .collect::<Result<_>>()?;
    let refs: Vec<(String, f64)> = (references.iter().map(pair))
        .map(|p| {
            let (a, b) = p?;
            let v = b.parse::<f64>();
            Ok((
                a,
                v.with_context(|| format!("--reference: '{b}' is not a number"))?,
            ))
        })
        .collect::<Result<_>>()?;
    let rounds = runs
        .iter()
        .map(|d| load_rounds(d))
        .collect::<Result<Vec<_>>>()?;
    let md = table(&rounds, &evals)?;
    if let Some(dir) = out.parent() {
        std::fs::create_dir_all(dir)?;
    }
    crate::checkpoint::write_atomic(&out.with_extension("md"), md.as_bytes())?;
    plot(&rounds, &refs, out)?;
    Ok(format!(
        "{md}\nplot: {}",
        out.with_extension("png").display()
    ))
}
