//! [`FaerSvd`]: least squares through faer's thin SVD (a QR step first for tall matrices, then
//! Householder bidiagonalisation and faer's bidiagonal SVD: implicit QR sweeps for small
//! problems such as ours, divide and conquer for large ones). faer's `SolveLstsq::solve_lstsq`
//! on that SVD gives z = V S^-1 U^T b, and the covariance factor is V S^-2 V^T
//! (Golub & Van Loan, *Matrix Computations*, 4th ed., section 5.5).
use crate::pipeline::{Backend, numerical, solve_with};
use crate::solver::check_rcond;
use crate::{DEFAULT_RCOND, LeastSquares, LsqError, LsqSolution};
use faer::Mat;
use faer::linalg::solvers::{SolveLstsq, Svd};
use nalgebra::{DMatrix, DVector};

/// Least squares by the faer thin SVD of the column-scaled matrix.
///
/// `rcond` is the relative threshold on the scaled singular values (default [`DEFAULT_RCOND`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FaerSvd {
    rcond: f64,
}

impl FaerSvd {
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

impl Default for FaerSvd {
    fn default() -> Self {
        Self::new()
    }
}

fn to_faer(a: &DMatrix<f64>) -> Mat<f64> {
    Mat::from_fn(a.nrows(), a.ncols(), |i, j| a[(i, j)])
}

fn no_convergence(what: &str) -> LsqError {
    numerical(&format!("faer {what} did not converge"))
}

impl Backend for FaerSvd {
    type Factor = Svd<f64>;

    fn factor(&self, scaled: &DMatrix<f64>) -> Result<(DVector<f64>, Svd<f64>), LsqError> {
        let svd = to_faer(scaled).thin_svd().map_err(|_| no_convergence("thin SVD"))?;
        let sigma = svd.S().column_vector();
        Ok((DVector::from_fn(scaled.ncols(), |k, _| sigma[k]), svd))
    }

    fn right_singular_vectors(&self, scaled: &DMatrix<f64>, svd: Svd<f64>) -> Result<DMatrix<f64>, LsqError> {
        let (n, v) = (scaled.ncols(), svd.V());
        Ok(DMatrix::from_fn(n, n, |i, k| v[(i, k)]))
    }

    fn solve_full_rank(
        &self,
        scaled: &DMatrix<f64>,
        svd: Svd<f64>,
        b: &DVector<f64>,
    ) -> Result<(DVector<f64>, DMatrix<f64>), LsqError> {
        let n = scaled.ncols();
        let z = svd.solve_lstsq(Mat::from_fn(b.len(), 1, |i, _| b[i]));
        // W = V S^-1, covariance W W^T.
        let (sigma, v) = (svd.S().column_vector(), svd.V());
        let w = Mat::from_fn(n, n, |i, k| v[(i, k)] / sigma[k]);
        let cov = &w * w.transpose();
        Ok((DVector::from_fn(n, |j, _| z[(j, 0)]), DMatrix::from_fn(n, n, |i, j| cov[(i, j)])))
    }

    fn singular_values(&self, a: &DMatrix<f64>) -> Result<DVector<f64>, LsqError> {
        let s = to_faer(a).singular_values().map_err(|_| no_convergence("singular values"))?;
        Ok(DVector::from_vec(s))
    }
}

impl LeastSquares for FaerSvd {
    fn solve(&self, a: &DMatrix<f64>, b: &DVector<f64>, names: &[&str]) -> Result<LsqSolution, LsqError> {
        solve_with(self, a, b, names, self.rcond)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rcond_outside_the_open_unit_interval_is_rejected() {
        for bad in [0.0, 1.0, -1e-3, 2.0, f64::NAN, f64::NEG_INFINITY] {
            assert!(matches!(FaerSvd::with_rcond(bad), Err(LsqError::InvalidRcond { .. })), "{bad}");
        }
        assert_eq!(FaerSvd::with_rcond(0.5).map(|s| s.rcond()), Ok(0.5));
        assert_eq!(FaerSvd::default().rcond(), DEFAULT_RCOND);
    }

    #[test]
    fn conversion_keeps_every_entry() {
        let a = DMatrix::from_fn(3, 2, |i, j| (10 * i + j) as f64);
        let f = to_faer(&a);
        assert_eq!((f.nrows(), f.ncols()), (3, 2));
        for i in 0..3 {
            for j in 0..2 {
                assert_eq!(f[(i, j)], a[(i, j)]);
            }
        }
    }

    #[test]
    fn diagonal_system_has_closed_form_covariance() {
        // A = [diag(2, 5); 0]: x_j = b_j / d_j, (A^T A)^-1 = diag(1/4, 1/25), residual = b_3.
        let a = DMatrix::from_row_slice(3, 2, &[2.0, 0.0, 0.0, 5.0, 0.0, 0.0]);
        let b = DVector::from_vec(vec![1.0, 1.0, 3.0]);
        let sol = FaerSvd::new().solve(&a, &b, &["p", "q"]).expect("full rank");
        assert!((sol.x[0] - 0.5).abs() <= 1e-15 && (sol.x[1] - 0.2).abs() <= 1e-15);
        assert!((sol.cov_unscaled[(0, 0)] - 0.25).abs() <= 1e-15);
        assert!((sol.cov_unscaled[(1, 1)] - 0.04).abs() <= 1e-16);
        assert!(sol.cov_unscaled[(0, 1)].abs() <= 1e-16);
        assert!((sol.residual_norm - 3.0).abs() <= 1e-14);
        // s^2 = 9 / (3 - 2) and se_j = sqrt(s^2 / d_j^2) = 3 / d_j.
        let se = sol.std_errors();
        assert!((se[0] - 1.5).abs() <= 1e-14 && (se[1] - 0.6).abs() <= 1e-14);
        assert!((sol.singular_values[0] - 5.0).abs() <= 1e-14 && (sol.singular_values[1] - 2.0).abs() <= 1e-14);
    }
}
