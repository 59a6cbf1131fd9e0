//! Refinement of the search's designs in their continuous variables, with exact gradients
//! (the fills as functions of the variables, [`crate::DesignFills`], carry a dual number through
//! the propagation of the sensitivities). Every accepted point is feasible and lowers the cost,
//! so a result is never worse than its start.
//!
//! **The physical problem** (`physical.rs`, `multistart.rs`). Variables
//! `x = (T_1..T_n, f_1..f_n, a_1..a_n, r_1..r_n)` (`Layout::physical`): stage
//! times in `[t_min, t_max]`, commands in the engine's box `[trim - a_max, trim + a_max] ∩
//! [0, capacity]`, rates in `[r_min, r_max]`. At a fixed total duration `T` (a whole number of
//! sample intervals) the stage times also satisfy `sum T_k = T`: the samples are then fixed and
//! the cost is a continuous, piecewise smooth function of `x`.
//!
//! *Inner problem (fixed `T`)*: the spectral projected gradient (`spg.rs`). The gradient is exact
//! (of the integration at the search's tolerance): one dual-number propagation of the
//! sensitivities per variable, which also gives the derivative of the largest |alpha|.
//!
//! *Outer problem (`T`)*: a change of the total duration adds or removes a sample, a jump of the
//! cost, so `T` is searched on the sample grid: from the refined design, `T +- 8, 4, 2, 1`
//! samples with the stage times moved proportionally (and projected); the first improvement is
//! accepted and refined again. The best refined start is finished by a compass search
//! (`compass.rs`).
//!
//! **The report grid** (`grid.rs`): stage times, amplitudes and rates at the decisions'
//! directions and the search's total duration, by projected steepest descent.
mod compass;
mod grid;
mod multistart;
mod objective;
mod physical;
mod problem;
mod spg;

pub(crate) use grid::refine as refine_grid;
pub(crate) use multistart::refine_all;
pub(crate) use objective::Objective;
