//! Dense linear least squares with an honest rank decision, and Levenberg-Marquardt on it.
//!
//! * [`LeastSquares`]: min ||A x - b||_2 with named columns, returning an [`LsqSolution`]
//!   (solution, residual, singular values, (A^T A)^-1, noise variance and standard errors) or
//!   an [`LsqError`].
//! * [`NalgebraSvd`] (nalgebra SVD for the rank decision, Householder QR for the solution and
//!   covariance) and [`FaerSvd`] (faer thin SVD for everything): two independent backends
//!   behind the same trait.
//! * [`levenberg_marquardt`]: one damped Gauss-Newton loop over any [`Residuals`] problem,
//!   with Marquardt's scaling ([`marquardt_step`]) and damping schedule ([`Damping`]).
//! * [`colored_covariance`]: the covariance of an estimate corrected for colored (autocorrelated)
//!   residuals, the sandwich `M^-1 [sum_ij A_i^T R_vv(i - j) A_j] M^-1` of Klein & Morelli over
//!   `|i - j| <= L` lags with the Bartlett weights of Newey & West ([`LagWindow`],
//!   [`colored_middle`]), for any number of outputs per sample.
//! * [`BlockCompression`]: a tall system whose rows fall into blocks over few columns (the
//!   arrow of a per-dive calibration) replaced, block by block, by its QR factors: the same
//!   solution, singular values and covariance from a matrix with a few rows per block.
//!
//! Columns are scaled to unit norm before the decomposition (and the solution and covariance
//! unscaled afterwards), so the rank threshold `rcond` does not depend on the units of the
//! unknowns. A singular value of the scaled matrix below `rcond * sigma_max` is reported as
//! [`LsqError::RankDeficient`], naming the unknowns that cannot be separately identified;
//! nothing is ever regularised silently.
//!
//! ```
//! use lsq_solver::{LeastSquares, NalgebraSvd};
//! use nalgebra::{DMatrix, DVector};
//! // y = 1 + 2 t at t = 0, 1, 2.
//! let a = DMatrix::from_row_slice(3, 2, &[1.0, 0.0, 1.0, 1.0, 1.0, 2.0]);
//! let b = DVector::from_column_slice(&[1.0, 3.0, 5.0]);
//! let fit = NalgebraSvd::new().solve(&a, &b, &["intercept", "slope"]).unwrap();
//! assert!((fit.x[0] - 1.0).abs() < 1e-12 && (fit.x[1] - 2.0).abs() < 1e-12);
//! ```
#![deny(missing_docs)]

mod blocks;
mod colored;
mod damping;
mod faer_backend;
mod fft;
mod levenberg_marquardt;
mod nalgebra_backend;
mod pipeline;
mod solver;

pub use blocks::BlockCompression;
pub use colored::{LagWindow, colored_covariance, colored_middle};
pub use damping::{Damping, marquardt_step};
pub use faer_backend::FaerSvd;
pub use levenberg_marquardt::{Budget, LmOutcome, LmSettings, Residuals, Stop, Trial, levenberg_marquardt};
pub use nalgebra_backend::NalgebraSvd;
pub use solver::{DEFAULT_RCOND, LeastSquares, LsqError, LsqSolution};
