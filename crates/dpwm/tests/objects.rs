//! Pong's object metrics on synthetic frames: exact objects are found, a blurred paddle or ball
//! is not (a centred smear scores as badly as a missing object), a shifted one by its shift.

use dpwm::objects::{
    AGENT, BACKGROUND, BALL, OPPONENT, chase, compare, in_flight, locate, locate_bytes, snap,
    weight,
};

const W: usize = 160;

fn frame() -> Vec<u8> {
    BACKGROUND.repeat(W * W)
}

fn paint(f: &mut [u8], rows: std::ops::Range<usize>, cols: std::ops::Range<usize>, c: [u8; 3]) {
    for r in rows {
        for col in cols.clone() {
            f[(r * W + col) * 3..][..3].copy_from_slice(&c);
        }
    }
}

/// A frame as the game draws it: paddles 16 rows tall, a 4×2 ball.
fn scene(agent: usize, opponent: usize, ball: (usize, usize)) -> Vec<u8> {
    let mut f = frame();
    paint(&mut f, agent..agent + 16, 140..144, AGENT);
    paint(&mut f, opponent..opponent + 16, 16..20, OPPONENT);
    paint(&mut f, ball.0..ball.0 + 4, ball.1..ball.1 + 2, BALL);
    f
}

/// `f` averaged over `radius` rows above and below (a vertical smear, as the demo model drew).
fn smear(f: &[u8], radius: usize) -> Vec<u8> {
    let mut out = f.to_vec();
    for r in 0..W {
        for c in 0..W {
            for ch in 0..3 {
                let rows = r.saturating_sub(radius)..(r + radius + 1).min(W);
                let n = rows.len() as f32;
                let sum: f32 = rows.map(|rr| f[(rr * W + c) * 3 + ch] as f32).sum();
                out[(r * W + c) * 3 + ch] = (sum / n).round() as u8;
            }
        }
    }
    out
}

#[test]
fn weights_follow_the_line_from_the_background_to_the_colour() {
    assert_eq!(weight(&AGENT, AGENT), 1.0);
    assert_eq!(weight(&BACKGROUND, AGENT), 0.0);
    let half: Vec<u8> = (0..3)
        .map(|c| ((AGENT[c] as u16 + BACKGROUND[c] as u16) / 2) as u8)
        .collect();
    assert!((weight(&half, AGENT) - 0.5).abs() < 0.02);
    // The ball is not a paddle, nor a paddle the ball.
    assert_eq!(weight(&BALL, AGENT), 0.0);
    assert!(weight(&AGENT, BALL) < 0.5 && weight(&OPPONENT, BALL) < 0.5);
}

#[test]
fn the_objects_of_a_drawn_frame_are_found_where_they_are() {
    let o = locate(&scene(40, 100, (60, 70)), W);
    assert_eq!(o.agent.as_ref().unwrap().rows, (40..56).collect::<Vec<_>>());
    assert_eq!(o.agent.unwrap().centre(), 47.5);
    assert_eq!(o.opponent.unwrap().centre(), 107.5);
    assert_eq!(o.ball, Some((61.5, 70.5)));
    let empty = locate(&frame(), W);
    assert!(empty.agent.is_none() && empty.opponent.is_none() && empty.ball.is_none());
}

#[test]
fn a_shift_scores_its_size_and_a_blur_scores_as_a_miss() {
    let truth = scene(40, 100, (60, 70));
    let same = compare(&truth, &truth, W);
    let agent = same.agent.unwrap();
    assert_eq!((agent.dy, agent.iou, same.ball), (0.0, 1.0, Some(0.0)));
    // Shifted by 4 rows: |Δy| 4, IoU 12/20.
    let shifted = compare(&scene(44, 100, (60, 73)), &truth, W);
    assert_eq!(shifted.agent.unwrap().dy, 4.0);
    assert!((shifted.agent.unwrap().iou - 0.6).abs() < 1e-6);
    assert_eq!(shifted.ball, Some(3.0));
    // A vertical smear over ±24 rows keeps the paddles' mean row but draws nothing over ½: no
    // paddle, no ball — the frame's height as |Δy|, IoU 0 — though its pixel MSE is small.
    let blurred = compare(&smear(&truth, 24), &truth, W);
    let a = blurred.agent.unwrap();
    assert_eq!((a.dy, a.iou), (160.0, 0.0));
    assert_eq!(blurred.ball, Some(f32::INFINITY));
    // The smeared ball's weight where it was: 4 rows spread over 49, about 4/49 (the colours
    // round to bytes); the exact ball's is 1, and a ball 3 px off still lies within the radius.
    let peak = blurred.ball_peak.unwrap();
    assert!((peak - 4.0 / 49.0).abs() < 0.01, "{peak}");
    assert_eq!((same.ball_peak, shifted.ball_peak), (Some(1.0), Some(1.0)));
    let far = compare(&scene(40, 100, (60, 80)), &truth, W);
    assert_eq!(far.ball_peak, Some(0.0));
    // A light blur (±2 rows) keeps weights over ½ on the paddle's rows: still the paddle.
    let light = compare(&smear(&truth, 2), &truth, W).agent.unwrap();
    assert!(light.dy <= 1.0 && light.iou >= 0.8, "{light:?}");
    // No ball in the truth: nothing to score.
    let mut no_ball = scene(40, 100, (60, 70));
    paint(&mut no_ball, 60..64, 70..72, BACKGROUND);
    assert_eq!(compare(&truth, &no_ball, W).ball, None);
    assert_eq!(compare(&truth, &no_ball, W).ball_peak, None);
}

#[test]
fn the_chasing_player_sends_the_paddle_after_the_ball_and_waits_without_one() {
    // The agent's paddle at rows 60–75 (centre 67.5).
    let at = |ball: (usize, usize)| chase(&locate_bytes(&scene(60, 100, ball), W, W).unwrap());
    assert_eq!(at((20, 70)), 2, "the ball above: up");
    assert_eq!(at((120, 70)), 3, "the ball below: down");
    assert_eq!(at((66, 70)), 0, "the ball level with it: no-op");
    let places = locate_bytes(&frame(), W, W).unwrap();
    assert_eq!((places.agent, places.ball), (None, None));
    assert_eq!(chase(&places), 0, "nothing found: no-op");
    // RGBA frames give the same places.
    let rgb = scene(60, 100, (20, 70));
    let rgba: Vec<u8> = rgb
        .chunks_exact(3)
        .flat_map(|p| [p[0], p[1], p[2], 255])
        .collect();
    assert_eq!(
        locate_bytes(&rgba, W, W).unwrap(),
        locate_bytes(&rgb, W, W).unwrap()
    );
    assert!(locate_bytes(&rgb[1..], W, W).is_err());
}

#[test]
fn the_ball_is_in_flight_away_from_the_walls_only() {
    // A 4-row ball painted from row r has its centre at r + 1.5.
    let flying = |r: usize| in_flight(&locate_bytes(&scene(60, 100, (r, 80)), W, W).unwrap(), W);
    assert!(!flying(0) && !flying(4), "at the top wall");
    assert!(flying(5) && flying(80) && flying(151));
    assert!(!flying(152) && !flying(156), "at the bottom wall");
    assert!(
        !in_flight(&locate_bytes(&frame(), W, W).unwrap(), W),
        "no ball"
    );
}

#[test]
fn a_snapped_frame_keeps_its_objects_whole_and_drops_what_is_fainter() {
    let truth = scene(40, 90, (70, 80));
    // A drawn frame is its own snap.
    assert_eq!(snap(&truth, W, 0.5), truth);
    // The paddles at two thirds of their colours, a ghost ball at a quarter of its own.
    let blend = |c: [u8; 3], w: f32| -> [u8; 3] {
        std::array::from_fn(|i| {
            let (b, c) = (BACKGROUND[i] as f32, c[i] as f32);
            (b + w * (c - b)).round() as u8
        })
    };
    let mut drawn = frame();
    paint(&mut drawn, 40..56, 140..144, blend(AGENT, 0.67));
    paint(&mut drawn, 90..106, 16..20, blend(OPPONENT, 0.67));
    paint(&mut drawn, 70..74, 80..82, blend(BALL, 0.25));
    let mut paddles = frame();
    paint(&mut paddles, 40..56, 140..144, AGENT);
    paint(&mut paddles, 90..106, 16..20, OPPONENT);
    assert_eq!(snap(&drawn, W, 0.5), paddles);
    // Below the ghost's weight, the ghost is drawn whole too.
    assert_eq!(snap(&drawn, W, 0.2), truth);
}
