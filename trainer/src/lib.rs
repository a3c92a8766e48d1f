//! The dpwm trainer: datasets, training, evaluation and reports for the models of `dpwm`.

pub mod backend;
pub mod checkpoint;
pub mod config;
pub mod data;
pub mod episode;
pub mod eval;
pub mod memory;
pub mod object_scores;
pub mod optim;
pub mod plan;
pub mod plan_report;
pub mod play;
pub mod play_count;
pub mod python;
pub mod report;
pub mod repro;
pub mod reward_check;
pub mod stdout;
pub mod train;
pub mod windows;
