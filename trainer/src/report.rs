//! `dpwm report`: one Markdown table (the layout of paper Tab. 1) and one plot of endpoint MSE
//! against K (log y, one line per model) for several runs side by side.

use std::fmt::Write as _;
use std::path::Path;
use std::sync::OnceLock;

use anyhow::{Context, Result, bail};
use plotters::prelude::*;

use crate::eval::{EvalResult, HorizonScore};
use crate::object_scores::{ObjectScores, ObjectStats};

const FONT: &str = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

/// The table: one row per horizon, one column per model, raw and normalized MSE.
pub fn table(results: &[EvalResult], horizons: &[usize]) -> String {
    let mut s = String::new();
    let names: Vec<String> = results
        .iter()
        .map(|r| format!("{} ({}, {} steps)", label(r), r.kind, r.train_steps))
        .collect();
    let env = results.first().map(|r| r.env.as_str()).unwrap_or("");
    // Frames have no normalization: one table of pixel MSE.
    let pixels = is_pixels(env);
    let spaces: &[(&str, bool)] = if pixels {
        &[("pixels in [0, 1]", false)]
    } else {
        &[("raw state-space", false), ("normalized", true)]
    };
    for &(title, normalized) in spaces {
        let pick = |raw: f64, norm: f64| if normalized { norm } else { raw };
        let _ = writeln!(
            s,
            "\n**{env}: endpoint MSE, {title}** (lower is better; the lowest of each row in bold; references: `copy o_t` predicts no change, `mean o` the mean training observation)\n"
        );
        let _ = writeln!(s, "| K | {} | copy o_t | mean o |", names.join(" | "));
        let _ = writeln!(s, "|---:|{}---:|---:|", "---:|".repeat(names.len()));
        for &k in horizons {
            let cells: Vec<Option<(f64, usize)>> = results
                .iter()
                .map(|r| {
                    let x = r.scores.iter().find(|x| x.k == k)?;
                    Some((pick(x.mse_raw, x.mse_normalized), x.non_finite))
                })
                .collect();
            // The trivial references, on the first run's windows (the same for every run scored
            // on one dataset with one evaluation seed).
            let first = results
                .first()
                .and_then(|r| r.scores.iter().find(|x| x.k == k));
            let refs = [
                first.map(|x| pick(x.copy_mse_raw, x.copy_mse_normalized)),
                first.map(|x| pick(x.mean_mse_raw, x.mean_mse_normalized)),
            ];
            // Bold goes to the lowest entry of the row, a reference included.
            let best = cells
                .iter()
                .flatten()
                .map(|c| c.0)
                .chain(refs.iter().flatten().copied())
                .filter(|v| v.is_finite())
                .fold(f64::INFINITY, f64::min);
            let bold = |v: f64| {
                let t = number(v);
                if v == best { format!("**{t}**") } else { t }
            };
            let row: Vec<String> = cells
                .iter()
                .map(|c| match c {
                    None => "–".into(),
                    Some((v, _)) if !v.is_finite() => "N/A".into(),
                    Some((v, bad)) if *bad > 0 => format!("{} ({bad} N/A)", bold(*v)),
                    Some((v, _)) => bold(*v),
                })
                .collect();
            let [copy, mean] = refs.map(|v| v.map_or("–".to_string(), bold));
            let _ = writeln!(s, "| {k} | {} | {copy} | {mean} |", row.join(" | "));
        }
    }
    if pixels {
        objects_table(&mut s, results, &names, horizons);
    }
    s
}

/// Pong's objects per horizon: agent paddle `|Δy|` median / p90 and IoU, the opponent's `|Δy|`
/// median, the ball drawn within 4 px.
fn objects_table(s: &mut String, results: &[EvalResult], names: &[String], horizons: &[usize]) {
    let env = results.first().map(|r| r.env.as_str()).unwrap_or("");
    let _ = writeln!(
        s,
        "\n**{env}: objects** (agent paddle |Δy| median / p90 in px and row IoU; opponent |Δy| median; ball drawn within 4 px of the truth's, and the median largest ball weight there, ½ drawing it; by colour, `dpwm::objects`)\n"
    );
    let _ = writeln!(s, "| K | {} | copy o_t | mean o |", names.join(" | "));
    let _ = writeln!(s, "|---:|{}---:|---:|", "---:|".repeat(names.len()));
    let cell = |o: &ObjectStats| {
        format!(
            "{:.1} / {:.1}, IoU {:.2}; opp. {:.1}; ball {:.0} % (w {:.2})",
            o.agent_dy_median,
            o.agent_dy_p90,
            o.agent_iou,
            o.opponent_dy_median,
            100.0 * o.ball_found,
            o.ball_peak_median
        )
    };
    for &k in horizons {
        let at = |r: &EvalResult| r.scores.iter().find(|x| x.k == k)?.objects.clone();
        let row: Vec<String> = results
            .iter()
            .map(|r| at(r).map_or("–".into(), |o| cell(&o.model)))
            .collect();
        let first = results.first().and_then(at);
        let refs = |f: fn(&ObjectScores) -> &ObjectStats| {
            first.as_ref().map_or("–".into(), |o| cell(f(o)))
        };
        let (copy, mean) = (refs(|o| &o.copy), refs(|o| &o.mean));
        let _ = writeln!(s, "| {k} | {} | {copy} | {mean} |", row.join(" | "));
    }
}

/// A run's name in tables and legends: the last part of a path-like name
/// (`dmc/cheetah-run/random/dpwm` → `dpwm`), since one report shows one dataset.
fn label(r: &EvalResult) -> &str {
    r.model.rsplit('/').next().unwrap_or(&r.model)
}

fn is_pixels(env: &str) -> bool {
    matches!(
        dpwm::env_spaces(env),
        Ok((dpwm::ObsSpace::Pixels { .. }, _))
    )
}

/// Four significant digits, in scientific notation when very large or small.
fn number(v: f64) -> String {
    if v != 0.0 && !(1e-2..1e4).contains(&v.abs()) {
        format!("{v:.3e}")
    } else {
        format!("{v:.4}")
    }
}

/// Registers the labels' font with plotters, which keeps a `&'static` reference: the file is
/// read once per process, not leaked once per plot.
pub(crate) fn register_font() -> Result<()> {
    static FONT_BYTES: OnceLock<Vec<u8>> = OnceLock::new();
    let bytes = match FONT_BYTES.get() {
        Some(bytes) => bytes,
        None => {
            let bytes = std::fs::read(FONT).with_context(|| {
                format!("plot labels need {FONT} (apt-get install fonts-dejavu-core)")
            })?;
            FONT_BYTES.get_or_init(|| bytes)
        }
    };
    plotters::style::register_font("sans-serif", FontStyle::Normal, bytes)
        .map_err(|_| anyhow::anyhow!("{FONT} is not a usable font"))
}

/// Writes `stem.png` and `stem.svg`: normalized endpoint MSE against K, log y, one line per run
/// and the first run's two trivial references dashed.
pub fn plot(results: &[EvalResult], stem: &Path) -> Result<()> {
    register_font()?;
    let png = stem.with_extension("png");
    let svg = stem.with_extension("svg");
    draw(
        BitMapBackend::new(&png, (900, 560)).into_drawing_area(),
        results,
    )?;
    draw(
        SVGBackend::new(&svg, (900, 560)).into_drawing_area(),
        results,
    )?;
    Ok(())
}

fn draw<DB: DrawingBackend>(
    area: DrawingArea<DB, plotters::coord::Shift>,
    results: &[EvalResult],
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let series = |r: &EvalResult, f: fn(&HorizonScore) -> f64| -> Vec<(f64, f64)> {
        r.scores
            .iter()
            .map(|s| (s.k as f64, f(s)))
            .filter(|p| p.1.is_finite() && p.1 > 0.0)
            .collect()
    };
    let points = |r: &EvalResult| series(r, |s| s.mse_normalized);
    // The trivial references of the first run's windows, dashed.
    let refs: Vec<(&str, Vec<(f64, f64)>)> = results.first().map_or(vec![], |r| {
        vec![
            ("copy o_t", series(r, |s| s.copy_mse_normalized)),
            ("mean o", series(r, |s| s.mean_mse_normalized)),
        ]
    });
    let all: Vec<(f64, f64)> = results.iter().flat_map(points).collect();
    if all.is_empty() {
        bail!("nothing to plot: no finite scores");
    }
    let all: Vec<(f64, f64)> = all
        .into_iter()
        .chain(refs.iter().flat_map(|r| r.1.clone()))
        .collect();
    let k_max = all.iter().map(|p| p.0).fold(1.0, f64::max);
    let (lo, hi) = all.iter().fold((f64::INFINITY, 0f64), |(lo, hi), p| {
        (lo.min(p.1), hi.max(p.1))
    });
    // A diverged rollout would flatten every other line: clip the axis at 1e3 (a normalized MSE
    // far above the 1.0 of predicting the mean) and say so in the legend.
    let top = (hi * 1.5).min(1e3);
    area.fill(&WHITE).map_err(|e| anyhow::anyhow!("{e:?}"))?;
    let env = results.first().map(|r| r.env.as_str()).unwrap_or("");
    let pixels = is_pixels(env);
    let space = if pixels {
        "pixels in [0, 1]"
    } else {
        "normalized"
    };
    let mut chart = ChartBuilder::on(&area)
        .caption(
            format!("{env}: endpoint MSE ({space}) vs horizon K"),
            ("sans-serif", 22),
        )
        .margin(16)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(
            1f64..k_max,
            (lo / 1.5..top)
                .log_scale()
                .with_key_points(log_ticks(lo / 1.5, top)),
        )
        .map_err(|e| anyhow::anyhow!("{e:?}"))?;
    chart
        .configure_mesh()
        .x_desc("K")
        .y_desc("MSE")
        .x_label_formatter(&|x| format!("{x:.0}"))
        .y_label_formatter(&|y| format!("{y:.1e}"))
        .draw()
        .map_err(|e| anyhow::anyhow!("{e:?}"))?;
    for (i, r) in results.iter().enumerate() {
        let color = Palette99::pick(i).to_rgba();
        let pts = points(r);
        let clipped = pts
            .iter()
            .find(|p| p.1 > top)
            .map(|p| format!(", above the axis from K = {}", p.0));
        let pts: Vec<(f64, f64)> = pts.into_iter().map(|(k, v)| (k, v.min(top))).collect();
        chart
            .draw_series(LineSeries::new(pts, color.stroke_width(2)))
            .map_err(|e| anyhow::anyhow!("{e:?}"))?
            .label(format!(
                "{} ({}{})",
                label(r),
                r.kind,
                clipped.unwrap_or_default()
            ))
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
            });
    }
    for (i, (name, pts)) in refs.into_iter().enumerate() {
        let color = RGBColor(90, 90, 90).mix(if i == 0 { 0.5 } else { 0.9 });
        let pts: Vec<(f64, f64)> = pts.into_iter().map(|(k, v)| (k, v.min(top))).collect();
        chart
            .draw_series(DashedLineSeries::new(pts, 6, 4, color.stroke_width(2)))
            .map_err(|e| anyhow::anyhow!("{e:?}"))?
            .label(format!("{name} (reference)"))
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
            });
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::LowerRight)
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(|e| anyhow::anyhow!("{e:?}"))?;
    area.present().map_err(|e| anyhow::anyhow!("{e:?}"))?;
    Ok(())
}

/// Tick values for a log axis on `[lo, hi]`: powers of ten over more than three decades, 1-2-5
/// steps per decade over fewer, or 1..9 when those give fewer than four ticks (plotters' own log
/// ticks leave a range within one decade unlabeled).
fn log_ticks(lo: f64, hi: f64) -> Vec<f64> {
    let within = |mantissas: &[f64]| -> Vec<f64> {
        let (a, b) = (lo.log10().floor() as i32, hi.log10().ceil() as i32);
        (a..=b)
            .flat_map(|e| mantissas.iter().map(move |m| m * 10f64.powi(e)))
            .filter(|v| (lo..=hi).contains(v))
            .collect()
    };
    if hi / lo > 1e3 {
        return within(&[1.0]);
    }
    let ticks = within(&[1.0, 2.0, 5.0]);
    if ticks.len() >= 4 {
        return ticks;
    }
    within(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0])
}

/// Writes one run's `eval.json`, `eval.md` (the table at `horizons`) and `eval.png`/`eval.svg`
/// into `dir`, and returns the table.
pub fn write_run(dir: &Path, result: &EvalResult, horizons: &[usize]) -> Result<String> {
    let json = serde_json::to_string_pretty(result)?;
    crate::checkpoint::write_atomic(&dir.join("eval.json"), json.as_bytes())?;
    let md = table(std::slice::from_ref(result), horizons);
    std::fs::write(dir.join("eval.md"), &md)?;
    plot(std::slice::from_ref(result), &dir.join("eval"))?;
    Ok(md)
}

/// Writes the table of several runs to `stem.md` and their plot to `stem.png`/`stem.svg`;
/// returns the table.
pub fn write_report(results: &[EvalResult], horizons: &[usize], stem: &Path) -> Result<String> {
    let md = table(results, horizons);
    std::fs::write(stem.with_extension("md"), &md)?;
    plot(results, stem)?;
    Ok(md)
}

/// Reads `eval.json` of every run directory.
pub fn load(dirs: &[impl AsRef<Path>]) -> Result<Vec<EvalResult>> {
    dirs.iter()
        .map(|d| {
            let path = d.as_ref().join("eval.json");
            let bytes = std::fs::read(&path).with_context(|| {
                format!("cannot read {} (run `dpwm eval` first)", path.display())
            })?;
            serde_json::from_slice(&bytes)
                .with_context(|| format!("{} does not parse", path.display()))
        })
        .collect()
}
