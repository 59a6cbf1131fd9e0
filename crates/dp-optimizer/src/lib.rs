//! Optimal input design for identifying a glider's hydrodynamic coefficients: dynamic
//! programming over the stages of a ballast schedule, then a gradient refinement of its
//! continuous variables (the 2007 report, Fig. 6 and the surrounding text), and robust design
//! over a prior of the coefficients.
//!
//! # The problem
//!
//! A design is a sequence of stages (4 by default). The default, physical, problem
//! ([`Space::Physical`], bounds in [`Bounds`]): in each stage each engine is commanded anywhere
//! within `a_max` = 0.5 kg of its trim fill (the fill of the initial steady glide) and within
//! `0..=capacity` (a command at 0 or capacity is legal: the engine fills or empties
//! completely), pumping at one rate in 3-6 g/s for one stage time in 40-60 s. Commands are
//! relative to the *initial* trim fills, so every design stays within a fixed band around the
//! trim and a stage's commands do not depend on where the previous stage left the fills. The
//! report's narrower grid ([`Space::ReportGrid`], [`Grid`]: one amplitude for both engines,
//! absorb or drain each, commands beyond `0..capacity` illegal) is kept for Table 1.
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
//! Bellman's principle does not hold exactly: the search keeps a beam of partial designs
//! ranked by the criterion of their information plus a weak prior. In the physical space the
//! beam keeps the best first stages and the best continuation of each (diversity over width),
//! then the best finalists are refined in parallel in every variable with exact gradients
//! (spectral projected gradient with the |alpha| constraint's gradient, the total duration as a
//! discrete choice on the sample grid, a compass search to finish), accepting only feasible
//! improvements; the report's grid keeps its own refinement at a fixed total duration. The
//! search is a heuristic: a basin its grid misses is not found (docs/design.md).
#![deny(missing_docs)]

mod baseline;
mod config;
mod conventional;
mod criterion;
mod decision;
mod driver;
mod error;
mod fills;
mod keyword;
mod layout;
mod observation;
mod problem;
mod refine;
mod report;
mod result;
mod robust;
mod search;
mod space;
mod threads;

pub use config::{Bounds, Constraints, DesignConfig, Grid, SearchConfig};
pub use conventional::conventional;
pub use criterion::Criterion;
pub use decision::{
    Decision, StageChoice, command_box, legal_decisions, linspace, physical_decisions, schedule_of, schedule_of_stages,
};
pub use driver::{design, design_observed, evaluate_schedule, evaluate_schedule_observed, refine_stages};
pub use error::DesignError;
pub use fills::DesignFills;
pub use keyword::Keyword;
pub use observation::Observation;
pub use report::{DesignReport, ResultReport, StageRow, schedule_rows};
pub use result::{DesignResult, Evaluation, StageRecord};
pub use robust::{
    MAX_PRIOR_COEFFICIENT, MAX_PRIOR_SAMPLES, Prior, PriorCosts, PriorEntry, RobustOptions, RobustResult, design_robust,
};
pub use space::Space;
