//! Standard errors corrected for colored residuals: lsq-solver's residual-autocorrelation
//! sandwich ([`lsq_solver::colored_covariance`]; Klein & Morelli, *Aircraft System
//! Identification*, AIAA 2006, equation error in sec. 5.2, output error in sec. 6.2; summed over
//! `|k| <= L` lags with the Bartlett weights of Newey & West 1987) for the two estimators:
//!
//! ```text
//! Cov = M^-1 [ sum_i sum_j A_i^T R_vv(i - j) A_j ] M^-1,   R_vv(k) = 1/N sum_i v_i v_(i+k)^T
//! ```
//!
//! Equation error: `A_i = x_i^T` (the regressors, q = 1) and `M = X^T X`. Output error:
//! `A_i = R^-1 S_i` (the weighted sensitivities, q = 3) and `M = sum_i S_i^T R^-1 S_i`. White
//! residuals make the double sum `M` (the conventional covariance); colored ones (model error,
//! the smoothing of the differentiator, unmodelled dynamics) add the off-diagonal lags.
//!
//! The default `L = ceil(sqrt(N))` ([`LagWindow::Auto`](crate::LagWindow::Auto)) covers, for
//! N >= 100, the 2h = 10-sample correlation length that the default differentiator gives the
//! equation error.
use lsq_solver::colored_covariance;
use nalgebra::{DMatrix, DVector};

/// The corrected covariance of an equation-error estimate: regressors `x` (N x P), residuals
/// `v` (N) and `(X^T X)^-1`.
pub fn colored_covariance_equation_error(
    x: &DMatrix<f64>,
    v: &[f64],
    xtx_inv: &DMatrix<f64>,
    lags: usize,
) -> DMatrix<f64> {
    let rows: Vec<DMatrix<f64>> = (0..x.nrows()).map(|i| x.rows(i, 1).into_owned()).collect();
    let resid: Vec<DVector<f64>> = v.iter().map(|&r| DVector::from_element(1, r)).collect();
    colored_covariance(&rows, &resid, xtx_inv, lags)
}

/// The corrected covariance of an output-error estimate: weighted sensitivities
/// `a_i = R^-1 S_i` (3 x P each), output residuals `v_i` and `M^-1`.
pub fn colored_covariance_output_error(
    a: &[DMatrix<f64>],
    v: &[[f64; 3]],
    m_inv: &DMatrix<f64>,
    lags: usize,
) -> DMatrix<f64> {
    let resid: Vec<DVector<f64>> = v.iter().map(|r| DVector::from_row_slice(r)).collect();
    colored_covariance(a, &resid, m_inv, lags)
}

/// Square roots of a covariance's diagonal.
pub(crate) fn sqrt_diag(c: &DMatrix<f64>) -> Vec<f64> {
    (0..c.nrows()).map(|i| c[(i, i)].max(0.0).sqrt()).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{LagWindow, standard_normals};

    /// Both estimators' covariances are lsq-solver's sandwich of their rows and residuals, to
    /// the bit: the regressor rows with one residual each, and the weighted sensitivities with
    /// the three output residuals (the sandwich itself is tested in lsq-solver).
    #[test]
    fn both_estimators_are_the_general_sandwich() {
        let (n, lags) = (60, 6);
        let z = standard_normals(11, 8 * n + 4);
        let x = DMatrix::from_fn(n, 2, |i, j| if j == 0 { 1.0 } else { z[i] });
        let v: Vec<f64> = z[n..2 * n].to_vec();
        let inv = (x.transpose() * &x).try_inverse().unwrap();
        let rows: Vec<DMatrix<f64>> = (0..n).map(|i| DMatrix::from_row_slice(1, 2, &[1.0, z[i]])).collect();
        let scalars: Vec<DVector<f64>> = v.iter().map(|&r| DVector::from_column_slice(&[r])).collect();
        assert_eq!(
            colored_covariance_equation_error(&x, &v, &inv, lags),
            colored_covariance(&rows, &scalars, &inv, lags)
        );
        let a: Vec<DMatrix<f64>> =
            (0..n).map(|i| DMatrix::from_fn(3, 2, |r, c| z[2 * n + 3 * i + r] + c as f64)).collect();
        let r: Vec<[f64; 3]> = (0..n).map(|i| [z[5 * n + 3 * i], z[5 * n + 3 * i + 1], z[5 * n + 3 * i + 2]]).collect();
        let outputs: Vec<DVector<f64>> = z[5 * n..8 * n].chunks(3).map(DVector::from_column_slice).collect();
        let b = DMatrix::from_fn(2, 2, |i, j| z[8 * n + 2 * i + j]);
        let m_inv = &b * b.transpose() + DMatrix::identity(2, 2);
        assert_eq!(
            colored_covariance_output_error(&a, &r, &m_inv, lags),
            colored_covariance(&a, &outputs, &m_inv, lags)
        );
    }

    #[test]
    fn lag_zero_with_white_residuals_is_the_conventional_covariance() {
        // With R_vv(0) = s^2 exactly (residual of constant magnitude), lag 0 gives s^2 (X^T X)^-1.
        let n = 50;
        let x = DMatrix::from_fn(n, 2, |i, j| if j == 0 { 1.0 } else { i as f64 });
        let v: Vec<f64> = (0..n).map(|i| if i % 2 == 0 { 0.3 } else { -0.3 }).collect();
        let inv = (x.transpose() * &x).try_inverse().unwrap();
        let c = colored_covariance_equation_error(&x, &v, &inv, 0);
        let expect = &inv * 0.09;
        assert!((c - expect).abs().max() < 1e-15);
    }

    #[test]
    fn correction_sees_colored_noise_of_a_mean() {
        // The mean of AR(1) noise e_i = phi e_(i-1) + w_i: its variance is about
        // sigma_e^2 / N (1 + phi) / (1 - phi), three times the white-noise formula for phi = 0.5.
        // Averaged over 200 series of 2000 samples (L = 45), the corrected variance must sit
        // within 15 % of that: the Bartlett weights bias it low by about
        // sum_k k/(L+1) 2 phi^k / 3 = 2 %, the removed mean by about (2L + 1)/N = 4.5 %, and the
        // scatter of the average over 200 series is about 1 %.
        let (n, phi) = (2000, 0.5);
        let x = DMatrix::from_element(n, 1, 1.0);
        let inv = DMatrix::from_element(1, 1, 1.0 / n as f64);
        let mut ratio = 0.0;
        for seed in 0..200 {
            let w = standard_normals(seed, n);
            let mut e = vec![0.0; n];
            for i in 0..n {
                e[i] = w[i] + if i > 0 { phi * e[i - 1] } else { 0.0 };
            }
            let mean = e.iter().sum::<f64>() / n as f64;
            let v: Vec<f64> = e.iter().map(|x| x - mean).collect();
            let c = colored_covariance_equation_error(&x, &v, &inv, LagWindow::Auto.lags(n));
            let var_e = 1.0 / (1.0 - phi * phi);
            ratio += c[(0, 0)] / (var_e / n as f64 * (1.0 + phi) / (1.0 - phi));
        }
        ratio /= 200.0;
        assert!((ratio - 1.0).abs() < 0.15, "ratio {ratio}");
    }
}
