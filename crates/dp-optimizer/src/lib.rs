//! Optimal input design for identifying a glider's hydrodynamic coefficients: dynamic
//! programming over the stages of a ballast schedule, then a gradient refinement of its
//! continuous variables (the 2007 report, Fig. 6 and the surrounding text).
//!
//! # The problem
//!
//! A design is a sequence of stages. In each stage both engines are commanded to the reference
//! fills (those of the initial steady glide) plus or minus one amplitude, and pump at one
//! maximum rate for one stage time. The grid of the report: rates {3, 4, 5, 6} g/s, amplitudes
//! {0.1, ..., 0.5} kg, stage times {40, 50, 60} s, absorb or drain for each engine: 240
//! decisions per stage, 4 stages. Commands are relative to the *initial* trim fills, not to the
//! fills at the start of the stage, so that every design stays within a fixed band around the
//! trim (a drift of the mean fill would only make the glider sink or rise out of its depth
//! window) and so that a stage's commands do not depend on where the previous stage happened
//! to leave the fills. A decision whose command leaves `0..capacity` is not legal.
//!
//! Constraints: |alpha| below a limit (20 deg) over the whole run, an optional depth window and
//! an optional maximum duration, checked at every sample and on a finer monitoring grid.
//!
//! # The method and its limits
//!
//! The information matrix is additive over stages and a stage's contribution depends only on
//! the state and the sensitivities at its start, saved in a [`sensitivity::Checkpoint`]. The
//! search therefore extends partial designs stage by stage from their checkpoints, never
//! re-simulating a prefix. The criterion of the *sum* is not the sum of stage criteria, so
//! Bellman's principle does not hold exactly: the best continuation of a partial design depends
//! on its whole information, not on a scalar cost-to-go. The search keeps, at each stage, the
//! `beam_width` best partial designs (ranked by the criterion of their information plus a weak
//! prior that keeps early, still singular, matrices comparable) after removing dominated ones
//! (equal end state and fills, higher cost). With a beam as wide as the number of partial
//! designs this is exhaustive; a narrow beam can miss the optimum (tests measure the gap on a
//! small grid). The best final design is then refined by projected gradient steps on its
//! continuous variables with exact gradients, accepting only improvements.
#![deny(missing_docs)]

mod beam;
mod config;
mod conventional;
mod decision;
mod error;
mod multistart;
mod refine;
mod report;
mod robust;

pub use beam::{
    DesignResult, Evaluation, Observation, StageRecord, design, design_observed, evaluate_schedule,
    evaluate_schedule_observed,
};
pub use config::{Bounds, Constraints, DesignConfig, Grid, SearchConfig, Space};
pub use conventional::conventional;
pub use decision::{
    Decision, StageChoice, command_box, legal_decisions, linspace, physical_decisions, schedule_of, schedule_of_stages,
};
pub use error::DesignError;
pub use multistart::refine_stages;
pub use refine::DesignFills;
pub(crate) use refine::refine;
pub use report::{DesignReport, ResultReport, StageRow, schedule_rows};
pub use robust::{Prior, PriorCosts, PriorEntry, RobustOptions, RobustResult, design_robust};
