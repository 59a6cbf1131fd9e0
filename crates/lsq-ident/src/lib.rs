//! Least-squares identification of underwater-glider hydrodynamic coefficients.
//!
//! The solver layer is the `lsq-solver` crate, re-exported here: [`LeastSquares`] with its two
//! backends [`NalgebraSvd`] and [`FaerSvd`] (min ||A x - b||_2 with an honest rank decision,
//! [`LsqSolution`], [`LsqError`]) and the generic Levenberg-Marquardt loop
//! ([`levenberg_marquardt`] over a [`Residuals`] problem) that output error runs on.
//!
//! The identification methods built on it (the crate README, "Identification"):
//!
//! * [`Measurements`]: the `meas.csv` reader (`t,omega2,v1,v3`, extra columns allowed); bad
//!   lines are errors naming the line.
//! * [`IdentProblem`]: vehicle, engines, schedule, and the known initial state and fills.
//! * [`EquationError`]: the report's method (eqs. 13-14) with the [`SavitzkyGolay`]
//!   differentiator and [`TwinEngineGlider::inverse_hydro`](glider_model::TwinEngineGlider::inverse_hydro).
//! * [`OutputError`]: maximum likelihood by Gauss-Newton with a Levenberg-Marquardt safeguard
//!   on the exact sensitivities of the `sensitivity` crate.
//! * [`Identification`]: estimates, conventional and colored-residual corrected standard
//!   errors ([`LagWindow`]), residual statistics.
//! * [`IdentifyRequest`]: an identification as its user asks for it (the experiments' files,
//!   the method, the sensors, the estimated parameters, the start by the documented rule of
//!   [`InitialRequest`]), run to an [`IdentifyReport`] and the fitted vehicle file: what
//!   `glider identify` and the Python `identify` both call.
//! * [`MonteCarlo`]: seeded ([`add_noise`], ChaCha8 + Box-Muller), parallel studies reporting
//!   bias, spread and the honesty of the standard errors.
#![deny(missing_docs)]

mod data;
mod differentiate;
mod equation_error;
mod error;
mod finite;
mod identification;
mod method;
mod monte_carlo;
mod observed;
mod output_error;
mod report;
mod request;
mod start;
mod std_errors;
mod table;

pub use data::{InitialRow, Measurements};
pub use differentiate::SavitzkyGolay;
pub use equation_error::{EquationError, ThetaSource};
pub use error::IdentError;
pub use identification::{IdentProblem, Identification};
pub use lsq_solver::{
    Budget, DEFAULT_RCOND, Damping, FaerSvd, LagWindow, LeastSquares, LmOutcome, LmSettings, LsqError, LsqSolution,
    NalgebraSvd, Residuals, Stop, Trial, levenberg_marquardt, marquardt_step,
};
pub use method::Method;
pub use monte_carlo::{CoefficientStats, MonteCarlo, MonteCarloReport};
pub use observed::{InitialValues, ObservedData};
pub use output_error::{NoiseWeighting, OutputError};
pub use report::{FittedOutputs, IdentifyReport, InitialReport};
pub use request::{ExperimentInput, Identified, IdentifyRequest, MethodChoice, Source, StartFrom};
pub use sensitivity::{ExperimentSpec, InitialCondition, InitialState, Output, OutputSet};
pub use sensitivity::{NormalStream, add_noise, standard_normals};
pub use start::{InitialRequest, KnownStart, Start, StartSource};
pub use std_errors::{colored_covariance_equation_error, colored_covariance_output_error};
