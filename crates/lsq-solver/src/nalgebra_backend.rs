//! [`NalgebraSvd`]: nalgebra's Golub-Kahan-Reinsch SVD (Householder bidiagonalisation, then
//! implicit-shift QR sweeps; Golub & Van Loan section 8.6) for the singular values, the rank
//! test and the null-space diagnosis, and nalgebra's Householder QR of the scaled matrix for the
//! solution z = R^-1 Q^T b and the covariance factor R^-1 R^-T (Golub & Van Loan section 5.3).
//!
//! Why not the SVD vectors for the solution: in nalgebra 0.35 the singular values are accurate
//! to rounding, but U S V^T can miss the matrix by up to ~1e-8 relative when singular values
//! cluster (measured on random 8..60 x 1..7 matrices with scaled condition numbers below 1.25;
//! U and V stay orthogonal to a few 1e-15). Householder QR is backward stable, so on a full-rank,
//! column-scaled problem it is as accurate as a correct SVD; the diagnosis only needs V to ~0.1.
use crate::pipeline::{Backend, numerical, solve_with};
use crate::solver::check_rcond;
use crate::{DEFAULT_RCOND, LeastSquares, LsqError, LsqSolution};
use nalgebra::{DMatrix, DVector, Dyn, SVD};

/// Convergence tolerance of the SVD sweeps (nalgebra's own default).
const SVD_EPS: f64 = 5.0 * f64::EPSILON;

/// Least squares on the column-scaled matrix with nalgebra: SVD for the rank decision, QR for
/// the solution and covariance.
///
/// `rcond` is the relative threshold on the scaled singular values (default [`DEFAULT_RCOND`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NalgebraSvd {
    rcond: f64,
}

impl NalgebraSvd {
    /// A solver with `rcond` = [`DEFAULT_RCOND`] (1e-10).
    pub fn new() -> Self {
        Self { rcond: DEFAULT_RCOND }
    }

    /// A solver with the given relative threshold; rejects values outside (0, 1).
    pub fn with_rcond(rcond: f64) -> Result<Self, LsqError> {
        Ok(Self { rcond: check_rcond(rcond)? })
    }

    /// The relative threshold on singular values.
    pub fn rcond(&self) -> f64 {
        self.rcond
    }
}

impl Default for NalgebraSvd {
    fn default() -> Self {
        Self::new()
    }
}

/// A sweep budget far above the usual two or three sweeps per singular value, so that only a
/// genuine failure to converge reports an error instead of looping forever.
fn max_sweeps(n: usize) -> usize {
    1000 + 100 * n
}

fn svd(a: &DMatrix<f64>, vectors: bool) -> Result<SVD<f64, Dyn, Dyn>, LsqError> {
    SVD::try_new(a.clone(), false, vectors, SVD_EPS, max_sweeps(a.ncols()))
        .ok_or_else(|| numerical("nalgebra SVD did not converge"))
}

impl Backend for NalgebraSvd {
    type Factor = ();

    fn factor(&self, scaled: &DMatrix<f64>) -> Result<(DVector<f64>, ()), LsqError> {
        Ok((svd(scaled, false)?.singular_values, ()))
    }

    fn right_singular_vectors(&self, scaled: &DMatrix<f64>, _: ()) -> Result<DMatrix<f64>, LsqError> {
        let v_t = svd(scaled, true)?.v_t.ok_or_else(|| numerical("nalgebra SVD returned no V"))?;
        Ok(v_t.transpose())
    }

    fn solve_full_rank(
        &self,
        scaled: &DMatrix<f64>,
        _: (),
        b: &DVector<f64>,
    ) -> Result<(DVector<f64>, DMatrix<f64>), LsqError> {
        let n = scaled.ncols();
        let qr = scaled.clone().qr();
        let mut qtb = b.clone();
        qr.q_tr_mul(&mut qtb);
        let r = qr.r();
        let singular = || numerical("triangular factor R is singular");
        let z = r.solve_upper_triangular(&qtb.rows(0, n).into_owned()).ok_or_else(singular)?;
        let r_inv = r.solve_upper_triangular(&DMatrix::identity(n, n)).ok_or_else(singular)?;
        Ok((z, &r_inv * r_inv.transpose()))
    }

    fn singular_values(&self, a: &DMatrix<f64>) -> Result<DVector<f64>, LsqError> {
        Ok(svd(a, false)?.singular_values)
    }
}

impl LeastSquares for NalgebraSvd {
    fn solve(&self, a: &DMatrix<f64>, b: &DVector<f64>, names: &[&str]) -> Result<LsqSolution, LsqError> {
        solve_with(self, a, b, names, self.rcond)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rcond_outside_the_open_unit_interval_is_rejected() {
        for bad in [0.0, 1.0, -1e-3, 2.0, f64::NAN, f64::INFINITY] {
            assert!(matches!(NalgebraSvd::with_rcond(bad), Err(LsqError::InvalidRcond { .. })), "{bad}");
        }
        assert_eq!(NalgebraSvd::with_rcond(1e-8).map(|s| s.rcond()), Ok(1e-8));
        assert_eq!(NalgebraSvd::default().rcond(), DEFAULT_RCOND);
    }

    #[test]
    fn square_orthogonal_system_is_solved_exactly_with_no_dof() {
        // A = [[0.6, -0.8], [0.8, 0.6]] is orthogonal: x = A^T b, (A^T A)^-1 = I, all sigma = 1.
        let a = DMatrix::from_row_slice(2, 2, &[0.6, -0.8, 0.8, 0.6]);
        let b = DVector::from_vec(vec![1.0, 2.0]);
        let sol = NalgebraSvd::new().solve(&a, &b, &["p", "q"]).expect("full rank");
        let expected = a.transpose() * &b;
        assert!((&sol.x - &expected).norm() <= 1e-14 * expected.norm());
        assert!((&sol.cov_unscaled - DMatrix::identity(2, 2)).norm() <= 1e-14);
        assert!((sol.condition_number() - 1.0).abs() <= 1e-14);
        assert_eq!(sol.dof(2), 0);
        assert!(sol.noise_variance().is_nan());
    }

    #[test]
    fn right_singular_vectors_diagonalise_the_gram_matrix() {
        // V^T (A^T A) V = S^2 for the V used by the diagnosis (1e-12 relative to sigma_max^2).
        let a = DMatrix::from_fn(6, 3, |i, j| ((i * 3 + j) as f64 * 0.7).sin());
        let v = NalgebraSvd::new().right_singular_vectors(&a, ()).expect("converges");
        let (s, ()) = NalgebraSvd::new().factor(&a).expect("converges");
        let d = v.transpose() * a.transpose() * &a * &v;
        let err = (d - DMatrix::from_diagonal(&s.map(|s| s * s))).norm();
        assert!(err <= 1e-12 * s[0] * s[0], "{err:e}");
    }
}
