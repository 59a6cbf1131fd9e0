//! The smoothing differentiator of the equation-error method: a local polynomial
//! (Savitzky-Golay) fit.
//!
//! At sample `i` a polynomial `p(t) = c0 + c1 (t - t_i) + ... + c_d (t - t_i)^d` of degree `d`
//! is fitted by least squares to the `2h + 1` samples `i - h ..= i + h` (Savitzky & Golay 1964,
//! *Anal. Chem.* 36; Schafer 2011, "What is a Savitzky-Golay filter?", *IEEE Signal Process.
//! Mag.* 28), and `y'(t_i) = c1`. The fit uses the actual times, so irregular sampling is
//! handled exactly. Near the ends the window keeps its width and is shifted inside the data
//! (a one-sided fit there, less accurate and noisier).
//!
//! On a uniform grid with step `dt` and a symmetric window the error of the derivative is
//! `O(dt^(d+1))` for even `d` and `O(dt^d)` for odd `d` (degrees `2m - 1` and `2m` give the same
//! central derivative), while white noise of standard deviation `sigma` enters it with standard
//! deviation `sigma / dt * sqrt(3 / (h (h + 1) (2h + 1)))` for `d = 1, 2`. Both are real: the
//! equation-error estimates inherit the bias of the first and the errors-in-variables bias of
//! the second (Klein & Morelli 2006, sec. 5.1 on regressor noise).
use crate::IdentError;
use nalgebra::{DMatrix, DVector};

/// A local-polynomial (Savitzky-Golay) differentiator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SavitzkyGolay {
    half_width: usize,
    degree: usize,
}

impl Default for SavitzkyGolay {
    /// Cubic fits over 11 samples (h = 5, d = 3): fourth-order accurate in the middle of the
    /// data, and wide enough to average the noise of 1-s samples.
    fn default() -> Self {
        Self { half_width: 5, degree: 3 }
    }
}

impl SavitzkyGolay {
    /// The largest half width accepted: windows of up to 2001 samples.
    pub const MAX_HALF_WIDTH: usize = 1000;

    /// A fit of degree `degree` (1 to 6) over `2 half_width + 1` samples (more samples than
    /// coefficients: `2 half_width + 1 > degree + 1`; `half_width` at most
    /// [`Self::MAX_HALF_WIDTH`]).
    pub fn new(half_width: usize, degree: usize) -> Result<Self, IdentError> {
        if half_width > Self::MAX_HALF_WIDTH {
            return Err(IdentError::Invalid {
                field: "differentiator half width",
                value: half_width.to_string(),
                reason: format!("must be at most {} (a window of 2 h + 1 samples)", Self::MAX_HALF_WIDTH),
            });
        }
        if !(1..=6).contains(&degree) {
            return Err(IdentError::Invalid {
                field: "differentiator degree",
                value: degree.to_string(),
                reason: "must be 1 to 6".into(),
            });
        }
        if 2 * half_width <= degree {
            return Err(IdentError::Invalid {
                field: "differentiator half width",
                value: half_width.to_string(),
                reason: format!("a degree-{degree} fit needs 2 h + 1 > {}, i.e. h >= {}", degree + 1, degree / 2 + 1),
            });
        }
        Ok(Self { half_width, degree })
    }

    /// The half width h of the window (samples).
    pub fn half_width(&self) -> usize {
        self.half_width
    }

    /// The degree d of the local polynomial.
    pub fn degree(&self) -> usize {
        self.degree
    }

    /// The derivative of the samples `y` at the strictly increasing times `t`, at every sample.
    pub fn derivative(&self, t: &[f64], y: &[f64]) -> Result<Vec<f64>, IdentError> {
        let n = t.len();
        assert_eq!(n, y.len(), "one value per time");
        let w = 2 * self.half_width + 1;
        if n < w {
            return Err(IdentError::Invalid {
                field: "samples",
                value: n.to_string(),
                reason: format!("the differentiator needs at least 2 h + 1 = {w} samples"),
            });
        }
        let h = self.half_width;
        let mut out = Vec::with_capacity(n);
        // The weights depend only on the times; on a uniform grid they repeat, so cache them
        // by the (normalised) window offsets.
        let mut cache: Option<(Vec<f64>, usize, Vec<f64>)> = None;
        // Windows whose times are too unevenly spread for a fit (first and last sample index).
        let mut unfit: Vec<(usize, usize)> = Vec::new();
        for i in 0..n {
            let start = i.saturating_sub(h).min(n - w);
            let scale = t[start + w - 1] - t[start];
            let offsets: Vec<f64> = (start..start + w).map(|k| (t[k] - t[i]) / scale).collect();
            let pos = i - start;
            let weights = match &cache {
                Some((o, p, wts)) if *p == pos && same(o, &offsets) => wts.clone(),
                _ => match self.weights(&offsets) {
                    Some(wts) => {
                        cache = Some((offsets, pos, wts.clone()));
                        wts
                    }
                    None => {
                        unfit.push((start, start + w - 1));
                        out.push(f64::NAN);
                        continue;
                    }
                },
            };
            out.push(weights.iter().zip(&y[start..start + w]).map(|(a, b)| a * b).sum::<f64>() / scale);
        }
        unfit.dedup();
        if let (Some(&(a, b)), Some(&last)) = (unfit.first(), unfit.last()) {
            let gap = (a..b).map(|k| t[k + 1] - t[k]).fold(0.0, f64::max);
            let step = (a..b).map(|k| t[k + 1] - t[k]).fold(f64::INFINITY, f64::min);
            return Err(IdentError::Invalid {
                field: "sample times",
                value: format!("t = {} .. {} s", t[a], t[b]),
                reason: format!(
                    "the degree-{} Savitzky-Golay window of these {w} samples cannot be fitted: its times are too unevenly spread (a gap of {gap} s beside steps of {step} s); {} window(s) cannot be fitted, from t = {} s to t = {} s: split the data at the gap, or end the fit before it (--duration)",
                    self.degree,
                    unfit.len(),
                    t[a],
                    t[last.1],
                ),
            });
        }
        Ok(out)
    }

    /// Weights `g` with `c1 = sum_k g_k y_k` for the normalised offsets `s_k` (in [-1, 1]): the
    /// second row of the pseudo-inverse of the Vandermonde matrix `V_kj = s_k^j`; `None` when
    /// the Gram matrix is numerically singular (times clustered with a wide gap between them).
    fn weights(&self, s: &[f64]) -> Option<Vec<f64>> {
        let m = self.degree + 1;
        let v = DMatrix::from_fn(s.len(), m, |k, j| s[k].powi(j as i32));
        // c = (V^T V)^-1 V^T y; row 1 of (V^T V)^-1 V^T by solving (V^T V) x = e_1. The normal
        // equations are well conditioned for d <= 6 on [-1, 1] when the times are spread over
        // the window; a squared pivot ratio below 1e-10 (a condition number above about 1e10,
        // whose weights would lose most of their digits) means they are not.
        let vtv = v.transpose() * &v;
        let chol = vtv.cholesky()?;
        let pivots: Vec<f64> = (0..m).map(|j| chol.l_dirty()[(j, j)].powi(2)).collect();
        let (lo, hi) = pivots.iter().fold((f64::INFINITY, 0.0_f64), |(lo, hi), &p| (lo.min(p), hi.max(p)));
        if !(lo > 1e-10 * hi) {
            return None;
        }
        let mut e1 = DVector::zeros(m);
        e1[1] = 1.0;
        let x = chol.solve(&e1);
        Some((v * x).iter().copied().collect())
    }
}

fn same(a: &[f64], b: &[f64]) -> bool {
    a.iter().zip(b).all(|(x, y)| (x - y).abs() <= 1e-12)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn polynomials_of_the_fit_degree_are_differentiated_exactly() {
        // Irregular times; a cubic is reproduced by every cubic window, also at the ends.
        let t: Vec<f64> = (0..40).map(|k| k as f64 * 0.5 + 0.1 * (k as f64 * 1.7).sin()).collect();
        let f = |t: f64| 1.0 - 2.0 * t + 0.3 * t * t - 0.01 * t * t * t;
        let df = |t: f64| -2.0 + 0.6 * t - 0.03 * t * t;
        let y: Vec<f64> = t.iter().map(|&t| f(t)).collect();
        let d = SavitzkyGolay::new(3, 3).unwrap().derivative(&t, &y).unwrap();
        for (k, &tk) in t.iter().enumerate() {
            assert!((d[k] - df(tk)).abs() < 1e-10, "{k}: {} vs {}", d[k], df(tk));
        }
    }

    #[test]
    fn central_error_converges_at_the_stated_order() {
        // d = 3: O(dt^4) in the middle of the data (ratio 16 per halving of dt).
        let err = |dt: f64| {
            let t: Vec<f64> = (0..=(20.0 / dt) as usize).map(|k| k as f64 * dt).collect();
            let y: Vec<f64> = t.iter().map(|t| t.sin()).collect();
            let d = SavitzkyGolay::new(5, 3).unwrap().derivative(&t, &y).unwrap();
            let mid = t.len() / 2;
            (d[mid] - t[mid].cos()).abs()
        };
        let (e1, e2) = (err(0.1), err(0.05));
        let order = (e1 / e2).log2();
        assert!((order - 4.0).abs() < 0.2, "observed order {order} ({e1:e}, {e2:e})");
    }

    #[test]
    fn noise_gain_matches_the_formula() {
        // d = 2 weights: sum g_k^2 = 3 / (h (h+1) (2h+1)) / dt^2 (the variance of a least-squares slope) on a uniform grid.
        let h = 5;
        let t: Vec<f64> = (0..11).map(|k| k as f64 * 2.0).collect();
        let g = SavitzkyGolay::new(h, 2).unwrap();
        let mut gain = 0.0;
        for k in 0..11 {
            let mut e = vec![0.0; 11];
            e[k] = 1.0;
            gain += g.derivative(&t, &e).unwrap()[5].powi(2);
        }
        let expect = 3.0 / (h * (h + 1) * (2 * h + 1)) as f64 / 4.0;
        assert!((gain / expect - 1.0).abs() < 1e-12, "{gain} vs {expect}");
    }

    /// One long gap (t = 1..11 s, then 100000 s): the windows across it are named by time,
    /// not a panic; uniform and mildly irregular times are still fitted.
    #[test]
    fn windows_across_a_long_gap_are_named() {
        let mut t: Vec<f64> = (0..=11).map(f64::from).collect();
        t.push(100000.0);
        let y: Vec<f64> = t.iter().map(|t| t.sin()).collect();
        let e = SavitzkyGolay::default().derivative(&t, &y).unwrap_err().to_string();
        assert!(
            e.starts_with("sample times = t = 2 .. 100000 s: the degree-3 Savitzky-Golay window of these 11 samples cannot be fitted")
                && e.contains("a gap of 99989 s beside steps of 1 s"),
            "{e}"
        );
        let t: Vec<f64> = (0..30).map(|k| f64::from(k) + 0.4 * (f64::from(k) * 1.7).sin()).collect();
        assert!(SavitzkyGolay::default().derivative(&t, &t.clone()).is_ok());
    }

    /// Half widths are bounded before 2 h + 1 is formed (9223372036854775810 wrapped to 5).
    #[test]
    fn huge_half_widths_are_refused() {
        let e = SavitzkyGolay::new(9223372036854775810, 3).unwrap_err().to_string();
        assert!(e.starts_with("differentiator half width = 9223372036854775810: must be at most 1000"), "{e}");
        assert!(SavitzkyGolay::new(usize::MAX, 3).is_err());
        assert!(SavitzkyGolay::new(1000, 3).is_ok());
    }

    #[test]
    fn bad_settings_are_errors() {
        assert!(SavitzkyGolay::new(1, 3).is_err());
        assert!(SavitzkyGolay::new(5, 0).is_err());
        assert!(SavitzkyGolay::new(5, 3).unwrap().derivative(&[0.0, 1.0], &[0.0, 1.0]).is_err());
    }
}
