//! Rate-limited buoyancy engines for underwater gliders.
//!
//! Each engine receives a piecewise-constant command (kg of water, inside `0..=capacity`) and
//! a maximum pumping rate (kg/s). Its actual fill moves toward the command at exactly that rate
//! and stops there, so the fill is piecewise linear in time and is computed here exactly, with
//! every kink listed as a breakpoint for the integrators downstream.
//!
//! * [`Schedule`]: the input schedule, read from the CSV format
//!   `t_start_s,fore_cmd_kg,aft_cmd_kg,max_rate_kg_per_s`.
//! * [`FillTrajectory`]: the exact actual fills of both engines.
//! * [`TwinEngines`]: the report's pair of engines and its equivalent movable mass
//!   (report eqs. 10-12).
//! * [`generators`]: stage-wise pulses and square waves.
#![deny(missing_docs)]

mod engines;
mod error;
mod fill;
pub mod generators;
mod number;
mod schedule;
mod text;

pub use engines::{EquivalentMass, TwinEngines};
pub use error::ActuatorError;
pub use fill::FillTrajectory;
pub use number::show_number;
pub use schedule::{MAX_STAGES, Schedule, Stage};
pub use text::{MAX_TEXT_BYTES, read_text};
