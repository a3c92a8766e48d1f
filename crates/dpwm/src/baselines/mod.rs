//! Baselines of paper Sec. 3.1, behind the same [`crate::WorldModel`] trait as DPWM.

pub mod adm;
pub mod mosim;
pub mod one_step;
pub mod step;

pub use adm::{Adm, Backtrack};
pub use mosim::MoSim;
pub use one_step::OneStep;
pub use step::{ActionInput, Stepwise};
