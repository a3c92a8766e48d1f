//! Pong's objects located by their colours in an RGB frame, and how far a predicted frame's
//! objects are from the true frame's: metrics a blur cannot pass (pixel MSE can). A pixel
//! counts for an object with weight `w`, its position on the line from the background colour to
//! the object's colour, when it lies near that line; an object is the pixels with `w > ½`, so a
//! smear (`w` below ½ everywhere) is no object at all.

use serde::Serialize;

/// The background and the objects' colours in ALE Pong (RGB).
pub const BACKGROUND: [u8; 3] = [144, 72, 17];
pub const AGENT: [u8; 3] = [92, 186, 92];
pub const OPPONENT: [u8; 3] = [213, 130, 74];
pub const BALL: [u8; 3] = [236, 236, 236];
/// A ball counts as drawn where the truth has it when its centre is this close (pixels).
pub const BALL_RADIUS: f32 = 4.0;
/// The paddles' columns in the 160-wide crop (the agent's on the right).
pub const AGENT_COLUMNS: std::ops::Range<usize> = 140..144;
pub const OPPONENT_COLUMNS: std::ops::Range<usize> = 16..20;

/// `w` of `pixel` for `colour`: its projection on background → colour, in `[0, 1]`, or 0 when
/// the pixel lies farther from that line than a third of the colour's distance.
pub fn weight(pixel: &[u8], colour: [u8; 3]) -> f32 {
    let d: [f32; 3] = std::array::from_fn(|c| colour[c] as f32 - BACKGROUND[c] as f32);
    let p: [f32; 3] = std::array::from_fn(|c| pixel[c] as f32 - BACKGROUND[c] as f32);
    let dd: f32 = d.iter().map(|x| x * x).sum();
    let w = (p.iter().zip(&d).map(|(a, b)| a * b).sum::<f32>() / dd).clamp(0.0, 1.0);
    let off: f32 = p.iter().zip(&d).map(|(a, b)| (a - w * b).powi(2)).sum();
    if off > dd / 9.0 { 0.0 } else { w }
}

/// A paddle: the rows where its mean weight over its columns exceeds ½.
#[derive(Clone, Debug, PartialEq)]
pub struct Paddle {
    pub rows: Vec<usize>,
}

impl Paddle {
    /// The mean of its rows.
    pub fn centre(&self) -> f32 {
        self.rows.iter().sum::<usize>() as f32 / self.rows.len() as f32
    }
}

/// The objects of one frame; `None` where an object has no pixel over ½.
#[derive(Clone, Debug, PartialEq)]
pub struct Objects {
    pub agent: Option<Paddle>,
    pub opponent: Option<Paddle>,
    /// The ball's centre `(row, column)`.
    pub ball: Option<(f32, f32)>,
}

fn paddle(
    rgb: &[u8],
    width: usize,
    columns: std::ops::Range<usize>,
    colour: [u8; 3],
) -> Option<Paddle> {
    let height = rgb.len() / (3 * width);
    let n = columns.len() as f32;
    let rows: Vec<usize> = (0..height)
        .filter(|&r| {
            let w: f32 = columns
                .clone()
                .map(|c| weight(&rgb[(r * width + c) * 3..], colour))
                .sum();
            w / n > 0.5
        })
        .collect();
    (!rows.is_empty()).then_some(Paddle { rows })
}

/// The ball's centre `(row, column)` in an `H×W×3` RGB frame: the mean of its pixels over ½.
pub fn locate_ball(rgb: &[u8], width: usize) -> Option<(f32, f32)> {
    let (mut n, mut sum_r, mut sum_c) = (0usize, 0usize, 0usize);
    for (i, px) in rgb.chunks_exact(3).enumerate() {
        if weight(px, BALL) > 0.5 {
            (n, sum_r, sum_c) = (n + 1, sum_r + i / width, sum_c + i % width);
        }
    }
    (n > 0).then(|| (sum_r as f32 / n as f32, sum_c as f32 / n as f32))
}

/// Locates the paddles and the ball in an `H×W×3` RGB frame.
pub fn locate(rgb: &[u8], width: usize) -> Objects {
    Objects {
        agent: paddle(rgb, width, AGENT_COLUMNS, AGENT),
        opponent: paddle(rgb, width, OPPONENT_COLUMNS, OPPONENT),
        ball: locate_ball(rgb, width),
    }
}

/// A predicted paddle against the true one: `|Δy|` of the centres (the frame's height when the
/// prediction has none) and the intersection over union of their rows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PaddleError {
    pub dy: f32,
    pub iou: f32,
}

fn compare_paddle(
    pred: &Option<Paddle>,
    truth: &Option<Paddle>,
    height: usize,
) -> Option<PaddleError> {
    let truth = truth.as_ref()?;
    Some(match pred {
        None => PaddleError {
            dy: height as f32,
            iou: 0.0,
        },
        Some(p) => {
            let both = p.rows.iter().filter(|r| truth.rows.contains(r)).count();
            let either = p.rows.len() + truth.rows.len() - both;
            PaddleError {
                dy: (p.centre() - truth.centre()).abs(),
                iou: both as f32 / either as f32,
            }
        }
    })
}

/// How far a predicted frame's objects are from the true frame's; each `None` where the true
/// frame lacks the object (a paddle off screen, no ball in play).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Comparison {
    pub agent: Option<PaddleError>,
    pub opponent: Option<PaddleError>,
    /// The distance of the predicted ball from the true one (infinite when none is drawn).
    pub ball: Option<f32>,
    /// The largest ball weight `w` of the prediction within [`BALL_RADIUS`] of the true ball's
    /// centre: how near a model is to drawing it there (drawn from `w > ½`).
    pub ball_peak: Option<f32>,
}

/// Compares two `H×W×3` RGB frames by their objects.
pub fn compare(pred: &[u8], truth: &[u8], width: usize) -> Comparison {
    let height = truth.len() / (3 * width);
    let (p, t) = (locate(pred, width), locate(truth, width));
    Comparison {
        agent: compare_paddle(&p.agent, &t.agent, height),
        opponent: compare_paddle(&p.opponent, &t.opponent, height),
        ball: t.ball.map(|(r, c)| match p.ball {
            Some((pr, pc)) => ((pr - r).powi(2) + (pc - c).powi(2)).sqrt(),
            None => f32::INFINITY,
        }),
        ball_peak: t.ball.map(|centre| ball_peak(pred, width, centre)),
    }
}

/// The largest ball weight among the pixels within [`BALL_RADIUS`] of `(row, column)`.
fn ball_peak(rgb: &[u8], width: usize, (r, c): (f32, f32)) -> f32 {
    let (height, radius) = (rgb.len() / (3 * width), BALL_RADIUS);
    let span = |centre: f32, n: usize| {
        let lo = (centre - radius).ceil().max(0.0) as usize;
        lo..((centre + radius).floor() as usize + 1).min(n)
    };
    let mut peak = 0f32;
    for y in span(r, height) {
        for x in span(c, width) {
            if (y as f32 - r).powi(2) + (x as f32 - c).powi(2) <= radius * radius {
                peak = peak.max(weight(&rgb[(y * width + x) * 3..], BALL));
            }
        }
    }
    peak
}

/// A [`Comparison`] as the page and `episode.json` show it: `null` where the true frame lacks the
/// object, the ball's distance `-1` where the prediction draws none.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(rename_all = "camelCase")]
pub struct Scores {
    pub agent_dy: Option<f32>,
    pub agent_iou: Option<f32>,
    pub opponent_dy: Option<f32>,
    pub opponent_iou: Option<f32>,
    pub ball: Option<f32>,
}

impl From<Comparison> for Scores {
    fn from(c: Comparison) -> Self {
        Self {
            agent_dy: c.agent.map(|e| e.dy),
            agent_iou: c.agent.map(|e| e.iou),
            opponent_dy: c.opponent.map(|e| e.dy),
            opponent_iou: c.opponent.map(|e| e.iou),
            ball: c.ball.map(|d| if d.is_finite() { d } else { -1.0 }),
        }
    }
}

/// Where [`locate`] finds the objects, as the page and the JS API show them: each paddle's centre
/// row and the ball's centre `[row, column]`, `null` where the frame lacks one.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Places {
    pub agent: Option<f32>,
    pub opponent: Option<f32>,
    pub ball: Option<[f32; 2]>,
}

impl From<Objects> for Places {
    fn from(o: Objects) -> Self {
        Self {
            agent: o.agent.map(|p| p.centre()),
            opponent: o.opponent.map(|p| p.centre()),
            ball: o.ball.map(|(r, c)| [r, c]),
        }
    }
}

/// How far the ball may be from the agent's paddle's centre (rows) before [`chase`] moves it.
pub const DEAD_ZONE: f32 = 4.0;

/// The action (ALE Pong's) that moves the agent's paddle towards the ball, as the datasets'
/// `chase-ball` player does: 2 (up) where the ball's centre is more than [`DEAD_ZONE`] rows above
/// the paddle's, 3 (down) where it is as far below, else 0 (no-op), and 0 where either is not found.
pub fn chase(p: &Places) -> u8 {
    match (p.agent, p.ball) {
        (Some(paddle), Some([row, _])) if row < paddle - DEAD_ZONE => 2,
        (Some(paddle), Some([row, _])) if row > paddle + DEAD_ZONE => 3,
        _ => 0,
    }
}

/// How far (rows) from the frame's top and bottom rows a ball must be for [`in_flight`].
pub const WALL_MARGIN: f32 = 6.0;

/// Whether the frame shows the ball away from the walls, where two frames give its velocity:
/// at the top or bottom row the ball is clipped and two frames can straddle its bounce (a true
/// one at 8 rows a step reads as 1). Play re-anchors early on two such frames.
pub fn in_flight(p: &Places, height: usize) -> bool {
    p.ball
        .is_some_and(|[row, _]| row >= WALL_MARGIN && row <= height as f32 - 1.0 - WALL_MARGIN)
}

/// `v`, a `height × width` RGB or RGBA frame (the channels from its length), as RGB bytes.
fn rgb_bytes(what: &str, v: &[u8], height: usize, width: usize) -> crate::error::Result<Vec<u8>> {
    let plane = height.checked_mul(width).filter(|&p| p > 0);
    match plane.map(|p| (v.len() / p, v.len() % p)) {
        Some((3, 0)) => Ok(v.to_vec()),
        Some((4, 0)) => Ok(v.chunks_exact(4).flat_map(|p| [p[0], p[1], p[2]]).collect()),
        _ => Err(crate::error::Error::Shape {
            what: what.into(),
            expected: format!("a {height}×{width} RGB or RGBA frame"),
            got: format!("{} values", v.len()),
        }),
    }
}

/// [`locate`] in a frame of `height × width` RGB or RGBA bytes.
pub fn locate_bytes(frame: &[u8], height: usize, width: usize) -> crate::error::Result<Places> {
    Ok(locate(&rgb_bytes("frame", frame, height, width)?, width).into())
}

/// [`compare`] of two frames of `height × width` RGB or RGBA bytes (the channels from their
/// lengths).
pub fn compare_bytes(
    pred: &[u8],
    truth: &[u8],
    height: usize,
    width: usize,
) -> crate::error::Result<Scores> {
    let (pred, truth) = (
        rgb_bytes("pred", pred, height, width)?,
        rgb_bytes("truth", truth, height, width)?,
    );
    Ok(compare(&pred, &truth, width).into())
}

/// An `H×W×3` RGB frame as Pong draws it: each pixel the colour of the object it counts for
/// ([`weight`] over `at`, the largest where two do; a paddle only in its columns), every other
/// pixel the background. A frame the model imagined keeps its objects whole and loses its fainter
/// smears: a candidate for what play re-anchors on (`dpwm play --snap`), so that a ghost is not
/// fed back as if drawn.
pub fn snap(rgb: &[u8], width: usize, at: f32) -> Vec<u8> {
    rgb.chunks_exact(3)
        .enumerate()
        .flat_map(|(i, px)| {
            // Each paddle in its own columns, as `locate` finds it: elsewhere a faint ball would
            // weigh more as the opponent's colour than as its own.
            let column = i % width;
            let colours = [
                AGENT_COLUMNS.contains(&column).then_some(AGENT),
                OPPONENT_COLUMNS.contains(&column).then_some(OPPONENT),
                Some(BALL),
            ];
            colours
                .into_iter()
                .flatten()
                .map(|c| (weight(px, c), c))
                .filter(|(w, _)| *w > at)
                .max_by(|a, b| a.0.total_cmp(&b.0))
                .map_or(BACKGROUND, |(_, c)| c)
        })
        .collect()
}
