//! Least-squares identification of underwater-glider hydrodynamic coefficients.
//!
//! This release contains the solver layer that the identification methods are built on:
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
#![deny(missing_docs)]

mod faer_backend;
mod nalgebra_backend;
mod pipeline;
mod solver;

pub use faer_backend::FaerSvd;
pub use nalgebra_backend::NalgebraSvd;
pub use solver::{DEFAULT_RCOND, LeastSquares, LsqError, LsqSolution};
