//! The covariance of a least-squares estimate corrected for colored residuals: the
//! residual-autocorrelation sandwich of Klein & Morelli (*Aircraft System Identification*,
//! AIAA 2006; equation error in sec. 5.2, output error in sec. 6.2; derived in Morelli & Klein,
//! "Determining the accuracy of maximum likelihood parameter estimates with colored residuals",
//! NASA CR-4637, 1994), with the lag weights of Newey & West (1987, *Econometrica* 55).
//!
//! With rows `A_i` (q x P) and residuals `v_i` (q) at the samples `i = 1..N`,
//!
//! ```text
//! Cov = M^-1 [ sum_i sum_j A_i^T R_vv(i - j) A_j ] M^-1,   R_vv(k) = 1/N sum_i v_i v_(i+k)^T
//! ```
//!
//! A linear fit: `A_i = x_i^T` (the regressors, q = 1) and `M = X^T X`. A weighted fit of q
//! outputs per sample: `A_i = R^-1 S_i` (the weighted sensitivities or Jacobian rows of sample
//! i) and `M = sum_i S_i^T R^-1 S_i`. White residuals make the double sum `M` (the conventional
//! covariance); colored ones (model error, smoothing of the data, unmodelled dynamics) add the
//! off-diagonal lags.
//!
//! **Which lags.** Klein & Morelli sum every lag `|i - j| <= N - 1` with unit weight. The sample
//! autocorrelation at large lags is pure estimation noise, and the unweighted sum need not be
//! positive semi-definite. Here the sum runs over `|k| <= L` with Bartlett weights
//! `1 - |k| / (L + 1)` (Newey & West 1987), which keeps the estimate positive semi-definite.
//! The default `L = ceil(sqrt(N))` ([`LagWindow::Auto`]) grows with N (so the estimate stays
//! consistent), while `L / N -> 0`.
//!
//! The lagged correlations are summed directly for few lags and by the fast Fourier transform
//! (`fft.rs`) for many, so the correction costs `O(N log N)` at the default lags.
use crate::fft::Fft;
use nalgebra::{Complex, DMatrix, DVector};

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
///
/// Computed as `S + S^T - T_0` with `S = sum_(k=0..L) c_k T_k` (`c_0 = 1`, `c_k = w_k`) and
/// `T_k = sum_i A_i^T R_vv(k) A_(i+k)`, and `S` in turn as
/// `S[p, p'] = sum_a sum_i A_i[a, p] Z_(a, p')(i)` with the lagged sums
/// `Z_(a, p')(i) = sum_b sum_k c_k R_ab(k) A_(i+k)[b, p']`. Both `R_vv(k)` and `Z` are
/// correlations of series of length N with lags up to L: summed directly (`O(N L)`) for few
/// lags, by the fast Fourier transform (`O(N log N)`) from `FFT_FROM_LAGS` = 128 lags on.
///
/// Panics unless there is one residual per row block.
pub fn colored_middle(rows: &[DMatrix<f64>], resid: &[DVector<f64>], lags: usize) -> DMatrix<f64> {
    let n = rows.len();
    assert_eq!(n, resid.len(), "one residual per row block");
    let p = rows.first().map_or(0, |r| r.ncols());
    if n == 0 {
        return DMatrix::zeros(p, p);
    }
    let lags = lags.min(n - 1);
    let method = if lags >= FFT_FROM_LAGS { Correlation::Fft } else { Correlation::Direct };
    middle_with(rows, resid, lags, method)
}

/// From this many lags on, the correlations are computed by the fast Fourier transform (below
/// it the direct sums are cheaper: about `q^2 P (L + 1)` multiply-adds per sample against
/// about 60 transforms of `O(log N)` each per sample).
const FFT_FROM_LAGS: usize = 128;

/// How the lagged correlations are summed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Correlation {
    Direct,
    Fft,
}

/// [`colored_middle`] by the given method (both give the same matrix to rounding). `S` is built one
/// column `p'` at a time, so that besides the rows only a few series of length N are held.
fn middle_with(rows: &[DMatrix<f64>], resid: &[DVector<f64>], lags: usize, method: Correlation) -> DMatrix<f64> {
    let n = rows.len();
    let p = rows[0].ncols();
    let q = resid[0].len();
    // Series: residual component a, and A[b, c] over the samples.
    let v: Vec<Vec<f64>> = (0..q).map(|a| resid.iter().map(|r| r[a]).collect()).collect();
    let col = |b: usize, c: usize| -> Vec<f64> { rows.iter().map(|r| r[(b, c)]).collect() };
    let weight = |k: usize| if k == 0 { 1.0 } else { 1.0 - k as f64 / (lags as f64 + 1.0) };
    let fft = (method == Correlation::Fft).then(|| Fft::at_least(n + lags + 1));
    // g[a][b][k] = c_k R_ab(k), R_ab(k) = 1/N sum_i v_a(i) v_b(i + k).
    let mut g = vec![vec![vec![0.0; lags + 1]; q]; q];
    match &fft {
        None => {
            for a in 0..q {
                for b in 0..q {
                    for k in 0..=lags {
                        let r: f64 = (0..n - k).map(|i| v[a][i] * v[b][i + k]).sum::<f64>() / n as f64;
                        g[a][b][k] = weight(k) * r;
                    }
                }
            }
        }
        Some(fft) => {
            let vf: Vec<Vec<Complex<f64>>> = v.iter().map(|s| fft.forward_real(s.iter().copied())).collect();
            for a in 0..q {
                for b in 0..q {
                    // sum_i v_a(i) v_b(i + k): the inverse of conj(V_a) V_b at k.
                    let prod: Vec<Complex<f64>> = vf[a].iter().zip(&vf[b]).map(|(x, y)| x.conj() * y).collect();
                    let r = fft.inverse_real(prod);
                    for k in 0..=lags {
                        g[a][b][k] = weight(k) * r[k] / n as f64;
                    }
                }
            }
        }
    }
    let gf: Option<Vec<Vec<Vec<Complex<f64>>>>> = fft
        .as_ref()
        .map(|fft| g.iter().map(|ga| ga.iter().map(|gab| fft.forward_real(gab.iter().copied())).collect()).collect());
    let mut s = DMatrix::zeros(p, p);
    for c in 0..p {
        let x: Vec<Vec<f64>> = (0..q).map(|b| col(b, c)).collect();
        let xf: Option<Vec<Vec<Complex<f64>>>> =
            fft.as_ref().map(|fft| x.iter().map(|xb| fft.forward_real(xb.iter().copied())).collect());
        for a in 0..q {
            // Z_(a, c)(i) = sum_b sum_k g_ab(k) A_(i+k)[b, c].
            let z: Vec<f64> = match (&fft, &gf, &xf) {
                (Some(fft), Some(gf), Some(xf)) => {
                    // sum_k g(k) x(i + k): the inverse of conj(G) X at i, summed over b.
                    let mut acc = vec![Complex::new(0.0, 0.0); fft.len()];
                    for b in 0..q {
                        for ((s, gv), xv) in acc.iter_mut().zip(&gf[a][b]).zip(&xf[b]) {
                            *s += gv.conj() * xv;
                        }
                    }
                    let mut full = fft.inverse_real(acc);
                    full.truncate(n);
                    full
                }
                _ => (0..n)
                    .map(|i| {
                        let kmax = lags.min(n - 1 - i);
                        (0..q).map(|b| (0..=kmax).map(|k| g[a][b][k] * x[b][i + k]).sum::<f64>()).sum()
                    })
                    .collect(),
            };
            for (r, zi) in rows.iter().zip(&z) {
                for p1 in 0..p {
                    s[(p1, c)] += r[(a, p1)] * zi;
                }
            }
        }
    }
    // T_0 = sum_i A_i^T R_vv(0) A_i.
    let r0 = DMatrix::from_fn(q, q, |a, b| g[a][b][0]);
    let mut t0 = DMatrix::zeros(p, p);
    for r in rows {
        t0 += r.transpose() * (&r0 * r);
    }
    let st = s.transpose();
    s + st - t0
}

/// The corrected covariance `M^-1 [middle] M^-1` of an estimate with the row blocks `rows`
/// (`A_i`, q x P each, any q), the residuals `resid` (`v_i`, q each) and `m_inv` (`M^-1`,
/// P x P), summed over `lags` lags (clipped to `N - 1`; [`LagWindow::lags`] gives the default).
/// The middle is [`colored_middle`].
///
/// Panics unless there is one residual per row block.
pub fn colored_covariance(
    rows: &[DMatrix<f64>],
    resid: &[DVector<f64>],
    m_inv: &DMatrix<f64>,
    lags: usize,
) -> DMatrix<f64> {
    m_inv * colored_middle(rows, resid, lags) * m_inv
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `n` numbers uniform in [-1, 1) from `seed` (Marsaglia's xorshift64*, Vigna 2016).
    fn uniforms(seed: u64, n: usize) -> Vec<f64> {
        let mut s = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
        (0..n)
            .map(|_| {
                s ^= s >> 12;
                s ^= s << 25;
                s ^= s >> 27;
                let bits = s.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11;
                2.0 * (bits as f64 / (1u64 << 53) as f64) - 1.0
            })
            .collect()
    }

    #[test]
    fn lag_window() {
        assert_eq!(LagWindow::Auto.lags(250), 16);
        assert_eq!(LagWindow::Auto.lags(2500), 50);
        assert_eq!(LagWindow::Lags(10).lags(5), 4);
    }

    /// The definition, `sum_(|k| <= L) w_k sum_i A_i^T R_vv(k) A_(i+k)`, summed term by term.
    fn middle_by_definition(rows: &[DMatrix<f64>], resid: &[DVector<f64>], lags: usize) -> DMatrix<f64> {
        let (n, p, q) = (rows.len(), rows[0].ncols(), resid[0].len());
        let mut mid = DMatrix::zeros(p, p);
        for k in 0..=lags.min(n - 1) {
            let mut r = DMatrix::zeros(q, q);
            for i in 0..n - k {
                r += &resid[i] * resid[i + k].transpose();
            }
            r /= n as f64;
            let mut t = DMatrix::zeros(p, p);
            for i in 0..n - k {
                t += rows[i].transpose() * (&r * &rows[i + k]);
            }
            let w = 1.0 - k as f64 / (lags as f64 + 1.0);
            mid += if k == 0 { t } else { (&t + t.transpose()) * w };
        }
        mid
    }

    /// Both ways of summing the lagged correlations (direct and by the FFT) equal the
    /// definition term by term, for q = 1 and q = 3 outputs, few and many lags.
    #[test]
    fn fast_sums_equal_the_definition() {
        for (n, q, p, lags) in [(40, 1, 2, 7), (300, 3, 6, 17), (500, 3, 4, 150), (257, 1, 2, 256)] {
            let z = uniforms(n as u64, n * (q + q * p));
            let resid: Vec<DVector<f64>> = (0..n).map(|i| DVector::from_fn(q, |a, _| z[i * q + a])).collect();
            let off = n * q;
            let rows: Vec<DMatrix<f64>> =
                (0..n).map(|i| DMatrix::from_fn(q, p, |a, c| z[off + i * q * p + a * p + c] + 0.5)).collect();
            let reference = middle_by_definition(&rows, &resid, lags);
            let scale = reference.abs().max();
            for method in [Correlation::Direct, Correlation::Fft] {
                let got = middle_with(&rows, &resid, lags, method);
                let err = (&got - &reference).abs().max() / scale;
                assert!(err < 1e-12, "n {n} q {q} p {p} L {lags} {method:?}: relative error {err:e}");
            }
        }
    }

    /// The correction of 200 000 samples of three outputs and six parameters at the default
    /// ceil(sqrt(N)) = 448 lags takes seconds, not minutes (it was O(N^1.5) with an allocation
    /// per term).
    #[test]
    fn many_samples_are_corrected_in_seconds() {
        let n = 200_000;
        let z = uniforms(5, 3 * n);
        let resid: Vec<DVector<f64>> = z.chunks(3).map(DVector::from_column_slice).collect();
        let a: Vec<DMatrix<f64>> =
            (0..n).map(|i| DMatrix::from_fn(3, 6, |r, c| ((i + r * 7 + c) % 11) as f64)).collect();
        let start = std::time::Instant::now();
        let c = colored_covariance(&a, &resid, &DMatrix::identity(6, 6), LagWindow::Auto.lags(n));
        assert!(c.iter().all(|v| v.is_finite()));
        let secs = start.elapsed().as_secs_f64();
        assert!(secs < 20.0, "{secs} s");
    }

    /// More lags than the record holds are clipped to N - 1 (the Bartlett weights then those
    /// of L = N - 1), for one and for three outputs per sample.
    #[test]
    fn lags_beyond_the_record_are_clipped() {
        let n = 40;
        let z = uniforms(3, 4 * n);
        let x = DMatrix::from_fn(n, 2, |i, j| if j == 0 { 1.0 } else { z[i] });
        let rows: Vec<DMatrix<f64>> = (0..n).map(|i| x.rows(i, 1).into_owned()).collect();
        let v: Vec<DVector<f64>> = z[n..2 * n].iter().map(|&r| DVector::from_element(1, r)).collect();
        let inv = (x.transpose() * &x).try_inverse().unwrap();
        let clipped = colored_covariance(&rows, &v, &inv, n - 1);
        assert_ne!(clipped, colored_covariance(&rows, &v, &inv, n - 2));
        for lags in [n, n + 1, 10 * n] {
            assert_eq!(colored_covariance(&rows, &v, &inv, lags), clipped, "{lags} lags");
        }
        let a: Vec<DMatrix<f64>> =
            (0..n).map(|i| DMatrix::from_fn(3, 2, |r, c| z[i] * (r + 1) as f64 + c as f64)).collect();
        let r: Vec<DVector<f64>> =
            (0..n).map(|i| DVector::from_column_slice(&[z[n + i], z[2 * n + i], z[3 * n + i]])).collect();
        let m_inv = DMatrix::identity(2, 2);
        assert_eq!(colored_covariance(&a, &r, &m_inv, 5 * n), colored_covariance(&a, &r, &m_inv, n - 1));
    }

    /// The covariance is the sandwich `M^-1 middle M^-1` of the definition's middle, for a full
    /// (not identity) `M^-1`.
    #[test]
    fn covariance_is_the_sandwich() {
        let (n, p, lags) = (60, 3, 6);
        let z = uniforms(11, n * 12 + 9);
        let a: Vec<DMatrix<f64>> = (0..n).map(|i| DMatrix::from_fn(3, p, |r, c| z[i * 9 + r * 3 + c] + 0.3)).collect();
        let resid: Vec<DVector<f64>> = z[9 * n..12 * n].chunks(3).map(DVector::from_column_slice).collect();
        let b = DMatrix::from_fn(p, p, |i, j| z[12 * n + i * 3 + j]);
        let m_inv = &b * b.transpose() + DMatrix::identity(p, p);
        let want = &m_inv * middle_by_definition(&a, &resid, lags) * &m_inv;
        let got = colored_covariance(&a, &resid, &m_inv, lags);
        assert!((&got - &want).abs().max() < 1e-12 * want.abs().max(), "{got} vs {want}");
    }
}
