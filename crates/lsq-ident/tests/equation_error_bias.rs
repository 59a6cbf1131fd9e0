//! The bias of equation error on noisy data, predicted from the noise of its regressors
//! (errors in the variables) and checked against Monte Carlo means, and its convergence to the
//! clean-data estimate as the noise goes to zero.
//!
//! # The prediction
//!
//! Each of the three regressions is `b_hat = (sum_k x~_k x~_k^T)^-1 sum_k x~_k y~_k`, with the
//! regressors `x~_k` (`V^2`, `V^2 alpha`, `V^2 alpha^2`) computed from the measured `v1, v3` at
//! sample k, and the force `y~_k` from the inverse dynamics at the measured state and the
//! Savitzky-Golay accelerations. For N samples the sums are N times averages that concentrate,
//! so to O(1/N) (Klein & Morelli 2006, sec. 5.1, the errors-in-variables limit)
//!
//! ```text
//! E[b_hat] = (sum_k E[x~_k x~_k^T])^-1 sum_k E[x~_k y~_k]
//! ```
//!
//! The per-sample expectations are over the noise that enters sample k, and only that noise
//! matters for them:
//!
//! * `v1, v3` at k: white, `sigma_v` each; they enter the regressors and the force. Through the
//!   accelerations they enter only by the filter's weight `w_kk` of sample k in its own
//!   derivative, zero in the interior (a symmetric window's derivative weights are odd) and not
//!   near the ends, where the window is one-sided.
//! * theta at k: the trapezoid integral of the measured Omega2 from the known theta(0), so its
//!   noise is `sum_j c_j n_j` (`c_j = (t_(j+1) - t_(j-1)) / 2` for j < k, `(t_k - t_(k-1)) / 2` for
//!   j = k), of variance `sigma_w^2 sum c_j^2`, correlated with the Omega2 noise at k by
//!   `sigma_w^2 c_k`; both enter the force only.
//! * the rest of the accelerations' noise (the other samples of the window) enters the force
//!   linearly (the inverse dynamics is `A(fills) accel - b(state)`) with zero mean and is
//!   independent of everything above, so it drops out of both expectations.
//!
//! The expectations are computed by Gauss-Hermite quadrature (5 nodes in each of the four
//! noise directions: exact for polynomials of degree 9 in the noise, whose relative size at the
//! report's noise is ~1e-2) of the clean-data quantities the estimator sees at zero noise: the
//! clean outputs, their Savitzky-Golay derivatives and the trapezoid theta. At zero noise the
//! prediction is the clean-data estimate itself; nothing in it uses the noisy runs.
//!
//! # Tolerances
//!
//! The Monte Carlo mean of R runs has the standard error `sem = sd / sqrt(R)`; the prediction
//! neglects the O(1/N) difference between the mean of a ratio and the ratio of means, of
//! relative size `var(sum x~ x~^T) / E[sum x~ x~^T]^2 ~ 2 / N = 1 %` of the noise-induced
//! shift. The bound is `4 sem + 3 %` of the predicted shift from the clean estimate (observed: within
//! 1 % of the shift and 2 sem; K_L at the report's noise 60.75 by Monte Carlo, 60.18 predicted,
//! 132.52 clean, 132.5 true).
mod common;
use common::*;
use glider_model::TwinEngineGlider;
use lsq_ident::{EquationError, FaerSvd, Method, MonteCarlo, SavitzkyGolay};
use nalgebra::{Matrix2, SVector, Vector2};
use sensitivity::NoiseModel;

/// Gauss-Hermite nodes and weights for E[f(Z)], Z ~ N(0, 1) (5 points, probabilists' form).
const GH_NODES: [f64; 5] =
    [-2.856_970_013_872_806, -1.355_626_179_974_266, 0.0, 1.355_626_179_974_266, 2.856_970_013_872_806];
const GH_WEIGHTS: [f64; 5] =
    [0.011_257_411_327_721, 0.222_075_922_005_613, 0.533_333_333_333_333, 0.222_075_922_005_613, 0.011_257_411_327_721];

/// The three regressions' rows `x` at `(v1, v3)`: lift, drag, moment.
fn rows(v1: f64, v3: f64) -> [[f64; 2]; 3] {
    let (q, alpha) = (v1 * v1 + v3 * v3, v3.atan2(v1));
    [[q, q * alpha], [q, q * alpha * alpha], [q, q * alpha]]
}

/// The predicted mean equation-error estimate (six K's) at noise `sigma = [Omega2, v1, v3]`.
fn predicted(sigma: [f64; 3]) -> [f64; 6] {
    let p = problem();
    let t_data = times(1.0);
    let (clean, _) = clean(&p, &t_data);
    let mut t = vec![0.0];
    t.extend_from_slice(&t_data);
    let series = |j: usize| -> Vec<f64> { std::iter::once(p.y0[3 + j]).chain(clean.y.iter().map(|y| y[j])).collect() };
    let sg = SavitzkyGolay::default();
    let s: Vec<Vec<f64>> = (0..3).map(series).collect();
    let d: Vec<Vec<f64>> = s.iter().map(|x| sg.derivative(&t, x).unwrap()).collect();
    let n = t.len();
    // The trapezoid theta of the clean Omega2 and the weights of its noise.
    let mut theta = vec![p.y0[2]; n];
    for k in 1..n {
        theta[k] = theta[k - 1] + 0.5 * (t[k] - t[k - 1]) * (s[0][k] + s[0][k - 1]);
    }
    let fills = p.fills().unwrap();
    let glider = TwinEngineGlider { vehicle: p.vehicle, engines: p.engines, hydro: p.hydro };
    let mut a = [Matrix2::zeros(); 3];
    let mut c = [Vector2::zeros(); 3];
    let mut theta_var_sum = 0.0;
    for k in 1..n {
        // Own weight of sample k in its derivative at k.
        let mut impulse = vec![0.0; n];
        impulse[k] = 1.0;
        let w_kk = sg.derivative(&t, &impulse).unwrap()[k];
        // theta noise: sum_j c_j n_j (Omega2 noise, n_0 = 0); c_k = (t_k - t_(k-1)) / 2.
        let c_k = 0.5 * (t[k] - t[k - 1]);
        if k > 1 {
            let c_prev = 0.5 * (t[k] - t[k - 2]);
            theta_var_sum += c_prev * c_prev;
        }
        let (var_th, cov) = (sigma[0].powi(2) * (theta_var_sum + c_k * c_k), sigma[0].powi(2) * c_k);
        // Cholesky of the (Omega2, theta) noise covariance.
        let l11 = sigma[0];
        let l21 = if l11 > 0.0 { cov / l11 } else { 0.0 };
        let l22 = (var_th - l21 * l21).max(0.0).sqrt();
        for (i1, z1) in GH_NODES.iter().enumerate() {
            for (i3, z3) in GH_NODES.iter().enumerate() {
                for (io, zo) in GH_NODES.iter().enumerate() {
                    for (it, zt) in GH_NODES.iter().enumerate() {
                        let w = GH_WEIGHTS[i1] * GH_WEIGHTS[i3] * GH_WEIGHTS[io] * GH_WEIGHTS[it];
                        let (n1, n3) = (sigma[1] * z1, sigma[2] * z3);
                        let (no, nt) = (l11 * zo, l21 * zo + l22 * zt);
                        let (om, v1, v3) = (s[0][k] + no, s[1][k] + n1, s[2][k] + n3);
                        let y = SVector::<f64, 6>::from([0.0, 0.0, theta[k] + nt, om, v1, v3]);
                        let acc = [d[0][k] + w_kk * no, d[1][k] + w_kk * n1, d[2][k] + w_kk * n3];
                        let f = glider.inverse_hydro(&y, fills.fills(t[k]), acc);
                        let rhs = [f.lift, f.drag, f.moment - p.hydro.k_omega2 * om];
                        for (e, x) in rows(v1, v3).iter().enumerate() {
                            let x = Vector2::new(x[0], x[1]);
                            a[e] += w * x * x.transpose();
                            c[e] += w * x * rhs[e];
                        }
                    }
                }
            }
        }
    }
    let mut out = [0.0; 6];
    for e in 0..3 {
        let b = a[e].lu().solve(&c[e]).unwrap();
        out[2 * e] = b[0];
        out[2 * e + 1] = b[1];
    }
    out
}

/// Monte Carlo means and standard deviations of 200 equation-error identifications at `sigma`.
fn monte_carlo(sigma: [f64; 3]) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let p = problem();
    let (clean, _) = clean(&p, &times(1.0));
    let mc = MonteCarlo::new(200, 30_000, NoiseModel::new(sigma).unwrap()).unwrap();
    let ee = Method::EquationError(EquationError::default());
    let r = mc.run(&p, &clean, &truth(), &ee, &FaerSvd::new()).unwrap();
    assert_eq!(r.failed, 0);
    let c = &r.coefficients;
    (c.iter().map(|c| c.mean).collect(), c.iter().map(|c| c.sd).collect(), c.iter().map(|c| c.sem).collect())
}

fn scaled(f: f64) -> [f64; 3] {
    NoiseModel::default().sigma().map(|s| s * f)
}

/// At the report's noise (and at half of it) the Monte Carlo means of the six K's agree with
/// the errors-in-variables prediction to `4 sem + 3 %` of the predicted shift, where the
/// shift itself is tens of sem: K_L, for one, is attenuated by about half.
#[test]
fn bias_at_the_reports_noise_is_the_errors_in_variables_prediction() {
    let zero = predicted([0.0; 3]);
    for f in [1.0, 0.5] {
        let pred = predicted(scaled(f));
        let (mean, _, sem) = monte_carlo(scaled(f));
        for j in 0..6 {
            let shift = pred[j] - zero[j];
            eprintln!(
                "noise x{f}: K[{j}] clean {:.5} predicted {:.5} Monte Carlo {:.5} (sem {:.2e}) truth {:.5}",
                zero[j],
                pred[j],
                mean[j],
                sem[j],
                truth()[j]
            );
            let tol = 4.0 * sem[j] + 0.03 * shift.abs();
            assert!(
                (mean[j] - pred[j]).abs() <= tol,
                "noise x{f}, K[{j}]: Monte Carlo mean {} vs predicted {} (clean {}, tolerance {tol:e})",
                mean[j],
                pred[j],
                zero[j]
            );
        }
    }
}

/// As the noise goes to zero the estimates converge to the clean-data estimate, which is the
/// truth to the differentiator's accuracy: the standard deviation falls in proportion to the
/// noise (the estimate is a smooth function of the data: ratio 0.5 per halving, within
/// 3 x 7 % for two sample standard deviations of 200 runs), and the mean's offset from the
/// clean estimate falls with its square (the errors-in-variables bias is second order:
/// ratio 1/4 per halving at small noise, checked on the prediction, whose Monte Carlo
/// agreement the test above establishes, and on the means within `4 sem`).
#[test]
fn estimates_converge_to_the_clean_estimate_as_the_noise_vanishes() {
    let zero = predicted([0.0; 3]);
    let k = truth();
    for j in 0..6 {
        assert!(scaled_error(zero[j], k[j]) < 2e-2, "clean estimate K[{j}] {} vs truth {}", zero[j], k[j]);
    }
    let (fa, fb) = (1.0 / 8.0, 1.0 / 16.0);
    let (ma, sa, _) = monte_carlo(scaled(fa));
    let (mb, sb, semb) = monte_carlo(scaled(fb));
    let (pa, pb) = (predicted(scaled(fa)), predicted(scaled(fb)));
    for j in 0..6 {
        let ratio = sb[j] / sa[j];
        assert!((ratio - 0.5).abs() < 0.1, "K[{j}]: sd {} at x{fb} vs {} at x{fa}: ratio {ratio}", sb[j], sa[j]);
        let q = (pb[j] - zero[j]) / (pa[j] - zero[j]);
        assert!((q - 0.25).abs() < 0.02, "K[{j}]: predicted offsets ratio {q}");
        assert!((mb[j] - pb[j]).abs() < 4.0 * semb[j] + 0.05 * (pb[j] - zero[j]).abs(), "K[{j}] at x{fb}");
        eprintln!(
            "K[{j}] offsets: x{fa} {:e}, x{fb} {:e} (Monte Carlo {:e}, {:e})",
            pa[j] - zero[j],
            pb[j] - zero[j],
            ma[j] - zero[j],
            mb[j] - zero[j]
        );
    }
}
