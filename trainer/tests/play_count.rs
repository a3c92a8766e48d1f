//! `dpwm play`'s counts over every step: a ball moving as Pong's is one found in two frames in a
//! row, 2 to 10 px apart along both axes, away from the walls.

use dpwm::objects::{Objects, Paddle};
use dpwm_trainer::play_count::Tally;

/// A ball's centre, where a frame shows one.
type Ball = Option<(f32, f32)>;

fn frame(ball: Ball) -> Objects {
    let paddle = || {
        Some(Paddle {
            rows: (60..76).collect(),
        })
    };
    Objects {
        agent: paddle(),
        opponent: paddle(),
        ball,
    }
}

#[test]
fn a_ball_moves_as_pongs_only_diagonally_between_the_walls() {
    let share = |moves: &[(Ball, Ball)]| {
        let mut tally = Tally::default();
        for &(now, before) in moves {
            tally.count(&frame(now), before, 160);
        }
        tally.shares()
    };
    // Pong's 4 px a step diagonally, and at 8 rows and 2 columns.
    let s = share(&[
        (Some((84.0, 84.0)), Some((80.0, 80.0))),
        (Some((72.0, 82.0)), Some((80.0, 80.0))),
    ]);
    assert_eq!((s.ball, s.ball_as_pong, s.both_paddles), (1.0, 1.0, 1.0));
    // Not: along a row, along a column, at the top edge, too fast, still, or first seen.
    let s = share(&[
        (Some((80.0, 84.0)), Some((80.0, 80.0))),
        (Some((100.0, 80.0)), Some((80.0, 80.0))),
        (Some((1.0, 84.0)), Some((5.0, 80.0))),
        (Some((100.0, 100.0)), Some((80.0, 80.0))),
        (Some((80.0, 80.0)), Some((80.0, 80.0))),
        (Some((80.0, 80.0)), None),
        (None, Some((80.0, 80.0))),
    ]);
    assert_eq!(s.ball_as_pong, 0.0);
    assert!((s.ball - 6.0 / 7.0).abs() < 1e-12);
    assert_eq!((s.opponent_with_ball, s.opponent_without_ball), (1.0, 1.0));
}
