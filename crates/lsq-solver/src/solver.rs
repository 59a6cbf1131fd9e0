//! The least-squares interface: the [`LeastSquares`] trait, its [`LsqSolution`] and [`LsqError`].
//!
//! Both backends solve min ||A x - b||_2 with orthogonal factorisations of the column-scaled
//! matrix (Golub & Van Loan, *Matrix Computations*, 4th ed., sections 5.3 and 5.5: QR and SVD
//! solutions, numerical rank): the SVD decides the rank, and (A^T A)^-1 is formed as V S^-2 V^T
//! or R^-1 R^-T with the scaling undone, never from A^T A. Rank-deficient problems are refused
//! with an error naming the coefficients that cannot be separately identified. Scaling the
//! columns to unit norm makes the rank threshold independent of the units of the coefficients
//! and is within a factor sqrt(n) of the best diagonal scaling for the condition number
//! (van der Sluis 1969, *Numer. Math.* 14). The statistics are the ordinary least-squares ones:
//! s^2 = |r|^2 / (m - n) and se_j = sqrt(s^2 [(A^T A)^-1]_jj).
use nalgebra::{DMatrix, DVector};
use thiserror::Error;

/// Default relative threshold on singular values: a singular value of the column-scaled
/// matrix below `DEFAULT_RCOND * sigma_max` makes the problem rank deficient.
///
/// With unit-norm columns, 1e-10 accepts scaled condition numbers up to 1e10 and flags exact
/// collinearities (whose computed singular values are O(1e-16) relative) with a wide margin.
pub const DEFAULT_RCOND: f64 = 1e-10;

/// A dense linear least-squares solver.
pub trait LeastSquares {
    /// Solves min ||A x - b||_2. `names` label the columns (used in rank-deficiency errors);
    /// `names.len() == A.ncols()`.
    ///
    /// Requires `b.len() == A.nrows()`, at least one column, at least as many rows as columns,
    /// finite entries, and full numerical rank (see [`LsqError::RankDeficient`]); nothing is
    /// regularised.
    fn solve(&self, a: &DMatrix<f64>, b: &DVector<f64>, names: &[&str]) -> Result<LsqSolution, LsqError>;
}

/// The solution of a full-rank least-squares problem with its diagnostics.
#[derive(Debug, Clone, PartialEq)]
pub struct LsqSolution {
    /// The minimiser x of ||A x - b||_2.
    pub x: DVector<f64>,
    /// The residual b - A x (one entry per row).
    pub residual: DVector<f64>,
    /// ||b - A x||_2.
    pub residual_norm: f64,
    /// Singular values of A itself (unscaled), descending.
    pub singular_values: DVector<f64>,
    /// Singular values of the column-scaled matrix (unit-norm columns), descending: the values
    /// the rank test compares with `rcond * sigma_max`.
    pub scaled_singular_values: DVector<f64>,
    /// (A^T A)^-1 = D^-1 (A_s^T A_s)^-1 D^-1 (D = diagonal of column norms, A_s = A D^-1), with
    /// (A_s^T A_s)^-1 = V S^-2 V^T from the SVD ([`FaerSvd`](crate::FaerSvd)) or R^-1 R^-T from
    /// the QR factor ([`NalgebraSvd`](crate::NalgebraSvd)); A^T A is never formed.
    pub cov_unscaled: DMatrix<f64>,
    /// Numerical rank (always `A.ncols()` for a returned solution).
    pub rank: usize,
}

impl LsqSolution {
    /// sigma_max / sigma_min of A (unscaled); infinite if sigma_min is zero.
    pub fn condition_number(&self) -> f64 {
        let n = self.singular_values.len();
        if n == 0 {
            return f64::NAN;
        }
        self.singular_values[0] / self.singular_values[n - 1]
    }

    /// Degrees of freedom of the residual for `rows` observations: rows - rank (0 if negative).
    pub fn dof(&self, rows: usize) -> usize {
        rows.saturating_sub(self.rank)
    }

    /// s^2 = |r|^2/(m-n), the unbiased estimate of the noise variance; NaN when m == n
    /// (no degrees of freedom left to estimate it).
    pub fn noise_variance(&self) -> f64 {
        let dof = self.dof(self.residual.len());
        if dof == 0 { f64::NAN } else { self.residual_norm * self.residual_norm / dof as f64 }
    }

    /// Standard errors sqrt(s^2 diag(cov_unscaled)); NaN when m == n.
    pub fn std_errors(&self) -> DVector<f64> {
        let s2 = self.noise_variance();
        DVector::from_fn(self.x.len(), |j, _| (s2 * self.cov_unscaled[(j, j)]).sqrt())
    }
}

/// Everything that can make a least-squares problem unsolvable.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum LsqError {
    /// Inconsistent sizes: need `rhs == rows`, `names == cols` and `cols >= 1`.
    #[error(
        "inconsistent sizes: A is {rows}x{cols}, b has {rhs} entries and there are {names} column names \
         (need b.len() == A.nrows(), names.len() == A.ncols() and at least one column)"
    )]
    Shape {
        /// Rows of A.
        rows: usize,
        /// Columns of A.
        cols: usize,
        /// Entries of b.
        rhs: usize,
        /// Number of column names.
        names: usize,
    },
    /// Fewer rows than unknowns.
    #[error("underdetermined: {rows} rows for {cols} unknowns (need rows >= {cols})")]
    Underdetermined {
        /// Rows of A.
        rows: usize,
        /// Columns of A (unknowns).
        cols: usize,
    },
    /// A NaN or infinity in A (`col` is `Some`) or in b (`col` is `None`); the first one in
    /// row-major order of A, then in b.
    #[error("{}", non_finite_message(.row, .col))]
    NonFinite {
        /// Zero-based row.
        row: usize,
        /// Zero-based column of A, or `None` for an entry of b.
        col: Option<usize>,
    },
    /// A singular value of the column-scaled matrix is below `threshold * sigma_max`.
    #[error(
        "rank deficient (rank {rank} of {cols}): coefficients [{}] cannot be separately identified \
         (sigma_min/sigma_max = {ratio:.3e} below threshold {threshold:.3e})",
        .involved.join(", ")
    )]
    RankDeficient {
        /// Numerical rank.
        rank: usize,
        /// Columns of A.
        cols: usize,
        /// sigma_min / sigma_max of the column-scaled matrix.
        ratio: f64,
        /// The relative threshold rcond.
        threshold: f64,
        /// Names of the columns taking part in the numerical null space.
        involved: Vec<String>,
    },
    /// The decomposition failed (no convergence, overflow).
    #[error("numerical failure: {message}")]
    Numerical {
        /// What went wrong.
        message: String,
    },
    /// A relative threshold outside the open interval (0, 1).
    #[error("rcond = {rcond} is outside the open interval (0, 1)")]
    InvalidRcond {
        /// The rejected value.
        rcond: f64,
    },
}

fn non_finite_message(row: &usize, col: &Option<usize>) -> String {
    match col {
        Some(col) => format!("non-finite entry in A at row {row}, column {col}"),
        None => format!("non-finite entry in b at row {row}"),
    }
}

/// Checks a relative threshold for the backends' `with_rcond`.
pub(crate) fn check_rcond(rcond: f64) -> Result<f64, LsqError> {
    if rcond > 0.0 && rcond < 1.0 { Ok(rcond) } else { Err(LsqError::InvalidRcond { rcond }) }
}
