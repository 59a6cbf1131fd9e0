//! Least-squares identification of underwater-glider hydrodynamic coefficients.
//!
//! The solver layer:
//!
//! * [`LeastSquares`]: min ||A x - b||_2 with named columns, returning an [`LsqSolution`]
//!   (solution, residual, singular values, (A^T A)^-1, noise variance and standard errors) or
//!   an [`LsqError`].
//! * [`NalgebraSvd`] (nalgebra SVD for the rank decision, Householder QR for the solution and
//!   covariance) and [`FaerSvd`] (faer thin SVD for everything): two independent backends
//!   behind the same trait.
//!
//! Columns are scaled to unit norm before the decomposition (and the solution and covariance
//! unscaled afterwards), so the rank threshold `rcond` does not depend on the units of the
//! coefficients. A singular value of the scaled matrix below `rcond * sigma_max` is reported as
//! [`LsqError::RankDeficient`], naming the coefficients that cannot be separately identified;
//! nothing is ever regularised silently.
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
//! * [`MonteCarlo`]: seeded ([`add_noise`], ChaCha8 + Box-Muller), parallel studies reporting
//!   bias, spread and the honesty of the standard errors.
#![deny(missing_docs)]

mod data;
mod differentiate;
mod equation_error;
mod error;
mod faer_backend;
mod fft;
mod finite;
pub mod flight;
mod identification;
mod monte_carlo;
mod nalgebra_backend;
mod noise;
mod observed;
mod output_error;
mod pipeline;
mod solver;
mod std_errors;

pub use data::{InitialRow, Measurements};
pub use differentiate::SavitzkyGolay;
pub use equation_error::{EquationError, ThetaSource};
pub use error::IdentError;
pub use faer_backend::FaerSvd;
pub use identification::{IdentProblem, Identification, Method};
pub use monte_carlo::{CoefficientStats, MonteCarlo, MonteCarloReport};
pub use nalgebra_backend::NalgebraSvd;
pub use noise::{NormalStream, add_noise, standard_normals};
pub use observed::{InitialValues, ObservedData};
pub use output_error::{NoiseWeighting, OutputError};
pub use sensitivity::{InitialState, Output, OutputSet};
pub use solver::{DEFAULT_RCOND, LeastSquares, LsqError, LsqSolution};
pub use std_errors::{LagWindow, colored_covariance_equation_error, colored_covariance_output_error};
