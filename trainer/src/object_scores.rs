//! Pong's object metrics per horizon ([`dpwm::objects`]) for `dpwm eval`: the paddles' `|Δy|`
//! (median, 90th percentile) and row IoU, and the ball drawn within 4 px, for the model and for
//! both references on the same windows.

pub use dpwm::objects::BALL_RADIUS;
use dpwm::objects::{Comparison, PaddleError, compare};
use serde::{Deserialize, Serialize};

/// One predictor's object metrics over a horizon's windows.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ObjectStats {
    /// Windows whose true frame shows the agent's paddle (the others are not scored).
    pub agent_windows: usize,
    pub agent_dy_median: f64,
    pub agent_dy_p90: f64,
    pub agent_iou: f64,
    pub opponent_windows: usize,
    pub opponent_dy_median: f64,
    pub opponent_dy_p90: f64,
    pub opponent_iou: f64,
    /// Windows whose true frame shows the ball.
    pub ball_windows: usize,
    /// The fraction of those where the prediction draws it within [`BALL_RADIUS`].
    pub ball_found: f64,
    /// The median distance where it does.
    pub ball_error_median: f64,
    /// The median and 90th percentile of the largest ball weight within [`BALL_RADIUS`] of the
    /// truth's ball (`Comparison::ball_peak`): how near the model is to drawing it (½ draws).
    #[serde(default)]
    pub ball_peak_median: f64,
    #[serde(default)]
    pub ball_peak_p90: f64,
}

/// The model's and both references' metrics at one horizon.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ObjectScores {
    pub model: ObjectStats,
    pub copy: ObjectStats,
    pub mean: ObjectStats,
}

/// A `C×H×W` frame in `[0, 1]` as `H×W×3` RGB bytes, rounded as the package draws it.
pub fn rgb(chw: &[f32], channels: usize, height: usize, width: usize) -> Vec<u8> {
    let rgba = dpwm::input::chw_to_rgba(chw, channels, height, width).expect("one whole frame");
    rgba.chunks_exact(4)
        .flat_map(|p| [p[0], p[1], p[2]])
        .collect()
}

/// Compares a predicted `C×H×W` frame with the true one.
pub fn compare_frames(
    pred: &[f32],
    truth: &[f32],
    channels: usize,
    height: usize,
    width: usize,
) -> Comparison {
    let (p, t) = (
        rgb(pred, channels, height, width),
        rgb(truth, channels, height, width),
    );
    compare(&p, &t, width)
}

/// The `q`-quantile of `v` (nearest rank; NaN for none).
fn quantile(v: &mut [f32], q: f64) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f32::total_cmp);
    v[((q * v.len() as f64).ceil() as usize).clamp(1, v.len()) - 1] as f64
}

fn mean(v: &[f32]) -> f64 {
    v.iter().map(|&x| x as f64).sum::<f64>() / v.len().max(1) as f64
}

/// Summarizes the comparisons of one predictor over a horizon's windows.
pub fn stats(c: &[Comparison]) -> ObjectStats {
    let a: Vec<PaddleError> = c.iter().filter_map(|x| x.agent).collect();
    let o: Vec<PaddleError> = c.iter().filter_map(|x| x.opponent).collect();
    let ball: Vec<f32> = c.iter().filter_map(|x| x.ball).collect();
    let mut found: Vec<f32> = ball.iter().copied().filter(|&d| d <= BALL_RADIUS).collect();
    let mut peak: Vec<f32> = c.iter().filter_map(|x| x.ball_peak).collect();
    let dy = |v: &[PaddleError]| v.iter().map(|e| e.dy).collect::<Vec<_>>();
    let iou = |v: &[PaddleError]| mean(&v.iter().map(|e| e.iou).collect::<Vec<_>>());
    let (mut ady, mut ody) = (dy(&a), dy(&o));
    ObjectStats {
        agent_windows: a.len(),
        agent_dy_median: quantile(&mut ady, 0.5),
        agent_dy_p90: quantile(&mut ady, 0.9),
        agent_iou: iou(&a),
        opponent_windows: o.len(),
        opponent_dy_median: quantile(&mut ody, 0.5),
        opponent_dy_p90: quantile(&mut ody, 0.9),
        opponent_iou: iou(&o),
        ball_windows: ball.len(),
        ball_found: found.len() as f64 / ball.len().max(1) as f64,
        ball_error_median: quantile(&mut found, 0.5),
        ball_peak_median: quantile(&mut peak, 0.5),
        ball_peak_p90: quantile(&mut peak, 0.9),
    }
}
