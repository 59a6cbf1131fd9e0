//! Standard errors corrected for colored residuals: the residual-autocorrelation sandwich of
//! Klein & Morelli (*Aircraft System Identification*, AIAA 2006; equation error in sec. 5.2,
//! output error in sec. 6.2; derived in Morelli & Klein, "Determining the accuracy of maximum
//! likelihood parameter estimates with colored residuals", NASA CR-4637, 1994).
//!
//! With rows `A_i` (q x P) and residuals `v_i` (q) at the samples `i = 1..N`,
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
//! **Which lags.** Klein & Morelli sum every lag `|i - j| <= N - 1` with unit weight. The sample
//! autocorrelation at large lags is pure estimation noise, and the unweighted sum need not be
//! positive semi-definite. Here the sum runs over `|k| <= L` with Bartlett weights
//! `1 - |k| / (L + 1)` (Newey & West 1987, *Econometrica* 55), which keeps the estimate positive
//! semi-definite. The default `L = ceil(sqrt(N))` grows with N (so the estimate stays
//! consistent), while `L / N -> 0`; for N >= 100 it covers the 2h = 10-sample correlation
//! length that the default differentiator gives the equation error.
use nalgebra::{DMatrix, DVector};

/// How many lags the correction sums.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LagWindow {
    /// `L = ceil(sqrt(N))` (see the module documentation).
    #[default]
    Auto,
    /// A fixed `L` (clipped to `N - 1`); `Lags(0)` gives `M^-1 (sum_i A_i^T R_vv(0) A_i) M^-1`.
    Lags(usize),
}

impl LagWindow {
    /// The number of lags L for `n` samples.
    pub fn lags(self, n: usize) -> usize {
        let l = match self {
            Self::Auto => (n as f64).sqrt().ceil() as usize,
            Self::Lags(l) => l,
        };
        l.min(n.saturating_sub(1))
    }
}

/// The middle of the sandwich, `sum_(|k| <= L) w_k sum_i A_i^T R_vv(k) A_(i+k)` (P x P).
pub(crate) fn colored_middle(rows: &[DMatrix<f64>], resid: &[DVector<f64>], lags: usize) -> DMatrix<f64> {
    let n = rows.len();
    assert_eq!(n, resid.len(), "one residual per row block");
    let p = rows.first().map_or(0, |r| r.ncols());
    let mut mid = DMatrix::zeros(p, p);
    for k in 0..=lags.min(n.saturating_sub(1)) {
        let q = resid[0].len();
        let mut r = DMatrix::zeros(q, q);
        for i in 0..n - k {
            r += &resid[i] * resid[i + k].transpose();
        }
        r /= n as f64;
        let mut t = DMatrix::zeros(p, p);
        for i in 0..n - k {
            t += rows[i].transpose() * (&r * &rows[i + k]);
        }
        if k == 0 {
            mid += t;
        } else {
            let w = 1.0 - k as f64 / (lags as f64 + 1.0);
            mid += (&t + t.transpose()) * w;
        }
    }
    mid
}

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
    xtx_inv * colored_middle(&rows, &resid, lags) * xtx_inv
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
    m_inv * colored_middle(a, &resid, lags) * m_inv
}

/// Square roots of a covariance's diagonal.
pub(crate) fn sqrt_diag(c: &DMatrix<f64>) -> Vec<f64> {
    (0..c.nrows()).map(|i| c[(i, i)].max(0.0).sqrt()).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::noise::standard_normals;

    #[test]
    fn lag_window() {
        assert_eq!(LagWindow::Auto.lags(250), 16);
        assert_eq!(LagWindow::Auto.lags(2500), 50);
        assert_eq!(LagWindow::Lags(10).lags(5), 4);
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
