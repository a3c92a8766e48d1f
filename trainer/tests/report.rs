//! `dpwm report`'s table and plot, from hand-made evaluation results.

use dpwm_trainer::eval::{EvalResult, HorizonScore};
use dpwm_trainer::report;

fn result(name: &str, env: &str, mse: &[(usize, f64)], copy: f64, mean: f64) -> EvalResult {
    EvalResult {
        model: name.into(),
        kind: "dpwm".into(),
        env: env.into(),
        dataset: "data/x".into(),
        dataset_hash: "h".into(),
        train_steps: 10,
        k_max: 100,
        scores: mse
            .iter()
            .map(|&(k, v)| HorizonScore {
                k,
                windows: 8,
                mse_raw: v,
                mse_normalized: v,
                non_finite: usize::from(!v.is_finite()),
                copy_mse_raw: copy,
                copy_mse_normalized: copy,
                mean_mse_raw: mean,
                mean_mse_normalized: mean,
                objects: None,
            })
            .collect(),
    }
}

#[test]
fn the_table_bolds_the_lowest_entry_references_included() {
    let a = result(
        "dmc/cheetah-run/random/dpwm",
        "cheetah-run",
        &[(1, 0.2), (16, 0.9)],
        0.5,
        0.6,
    );
    let b = result("adm3", "cheetah-run", &[(1, 0.3), (16, f64::NAN)], 0.5, 0.6);
    let t = report::table(&[a, b], &[1, 16]);
    assert!(
        t.contains("| dpwm (dpwm, 10 steps) | adm3 (dpwm, 10 steps) |"),
        "{t}"
    );
    assert!(
        t.contains("| 1 | **0.2000** | 0.3000 | 0.5000 | 0.6000 |"),
        "{t}"
    );
    // At K = 16 copying the start (0.5) beats the only finite model: the reference is bold.
    assert!(
        t.contains("| 16 | 0.9000 | N/A | **0.5000** | 0.6000 |"),
        "{t}"
    );
}

#[test]
fn the_plot_labels_a_log_axis_within_one_decade() {
    let r = result(
        "pong-dpwm",
        "pong",
        &[(1, 3.1e-4), (100, 4.0e-4), (400, 5.1e-4)],
        9e-4,
        4.9e-4,
    );
    let stem = std::env::temp_dir().join(format!("dpwm-report-{}", std::process::id()));
    report::plot(&[r], &stem).unwrap();
    let svg = std::fs::read_to_string(stem.with_extension("svg")).unwrap();
    assert!(
        svg.contains("pixels in [0, 1]"),
        "pixel MSE is not normalized"
    );
    let ticks = ["3.0e-4", "4.0e-4", "5.0e-4"];
    assert!(ticks.iter().all(|t| svg.contains(t)), "y ticks missing");
    assert!(std::fs::metadata(stem.with_extension("png")).unwrap().len() > 1000);
    for ext in ["svg", "png"] {
        std::fs::remove_file(stem.with_extension(ext)).unwrap();
    }
}

#[test]
fn object_metrics_summarize_misses_as_the_worst_and_render_for_pong() {
    use dpwm::objects::{Comparison, PaddleError};
    use dpwm_trainer::object_scores::{ObjectScores, stats};
    let hit = |dy: f32, iou: f32, ball: Option<f32>| Comparison {
        agent: Some(PaddleError { dy, iou }),
        opponent: None,
        ball,
        ball_peak: ball.map(|d| if d.is_finite() { 0.9 } else { 0.25 }),
    };
    // Ten windows: eight within 2 px, a smear (no paddle drawn: 160 px, IoU 0) and one at 9 px.
    let mut c: Vec<Comparison> = (0..8)
        .map(|i| hit(i as f32 / 4.0, 0.9, Some(1.0)))
        .collect();
    c.push(hit(160.0, 0.0, Some(f32::INFINITY)));
    c.push(hit(9.0, 0.5, None));
    let s = stats(&c);
    assert_eq!(
        (s.agent_windows, s.opponent_windows, s.ball_windows),
        (10, 0, 9)
    );
    assert_eq!((s.agent_dy_median, s.agent_dy_p90), (1.0, 9.0));
    assert!((s.agent_iou - (8.0 * 0.9 + 0.5) / 10.0).abs() < 1e-6);
    assert!((s.ball_found - 8.0 / 9.0).abs() < 1e-9 && s.ball_error_median == 1.0);
    assert!((s.ball_peak_median, s.ball_peak_p90) == (0.9f32 as f64, 0.9f32 as f64));
    assert!(s.opponent_dy_median.is_nan());
    let mut r = result("pong-dpwm", "pong", &[(1, 3e-4)], 9e-4, 5e-4);
    r.scores[0].objects = Some(ObjectScores {
        model: s.clone(),
        copy: s.clone(),
        mean: s,
    });
    let t = report::table(&[r], &[1]);
    assert!(t.contains("**pong: objects**"), "{t}");
    assert!(
        t.contains("| 1 | 1.0 / 9.0, IoU 0.77; opp. NaN; ball 89 % (w 0.90) |"),
        "{t}"
    );
}
