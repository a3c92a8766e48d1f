//! What `dpwm play` counts over every step of every start ([`Steps`]), of the imagined frames and
//! of the recorded ones at the same steps (true Pong).

use dpwm::objects::{Objects, Paddle};
use serde::Serialize;

/// How far a ball moving as Pong's does goes in a step along each axis (pixels), and how far from
/// the top and bottom rows it must be: true Pong's ball moves so in about three steps of four.
const MOVE: std::ops::RangeInclusive<f32> = 2.0..=10.0;
const WALL: f32 = 3.0;

/// Shares over every step of every start: both paddles found, the ball found, the ball moving as
/// Pong's does (found in the frame before too, 2 to 10 px from there along both axes, 3 rows or
/// more from the walls: not a ball left at the top edge or one that runs along a row or a column),
/// and the opponent's paddle found at the steps where the imagined frame shows the ball and where
/// it does not (the opponent follows the ball: once no ball is drawn, it goes too).
#[derive(Clone, Debug, Serialize)]
pub struct Steps {
    pub both_paddles: f64,
    pub ball: f64,
    pub ball_as_pong: f64,
    pub opponent_with_ball: f64,
    pub opponent_without_ball: f64,
}

/// The counts behind [`Steps`]: frames; with both paddles; with the ball; with the ball moving as
/// Pong's; with the ball and the opponent; without the ball; without the ball and with the opponent.
#[derive(Default)]
pub struct Tally([usize; 7]);

impl Tally {
    /// Counts the objects `o` of a `height`-row frame, the ball of the frame before `before`.
    pub fn count(&mut self, o: &Objects, before: Option<(f32, f32)>, height: usize) {
        let [frames, both, ball, as_pong, ball_opp, none, none_opp] = &mut self.0;
        let opponent = paddle(&o.opponent) as usize;
        *frames += 1;
        *both += paddle(&o.agent) as usize * opponent;
        *as_pong += o.ball.zip(before).is_some_and(|((r, c), (r0, c0))| {
            let walls = WALL..=height as f32 - 1.0 - WALL;
            MOVE.contains(&(r - r0).abs()) && MOVE.contains(&(c - c0).abs()) && walls.contains(&r)
        }) as usize;
        match o.ball {
            Some(_) => (*ball, *ball_opp) = (*ball + 1, *ball_opp + opponent),
            None => (*none, *none_opp) = (*none + 1, *none_opp + opponent),
        }
    }

    pub fn shares(&self) -> Steps {
        let [frames, both, ball, as_pong, ball_opp, none, none_opp] = self.0;
        let of = |c: usize, all: usize| c as f64 / all.max(1) as f64;
        Steps {
            both_paddles: of(both, frames),
            ball: of(ball, frames),
            ball_as_pong: of(as_pong, frames),
            opponent_with_ball: of(ball_opp, ball),
            opponent_without_ball: of(none_opp, none),
        }
    }
}

/// A paddle drawn as one: 4 to 24 rows over weight ½ (a true one has 16; a smear does not count).
pub fn paddle(p: &Option<Paddle>) -> bool {
    p.as_ref().is_some_and(|p| (4..=24).contains(&p.rows.len()))
}
