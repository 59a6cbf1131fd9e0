//! Equation-error identification, as the report does it (eqs. 13-14; the crate README, "Identification").
//!
//! 1. Differentiate the measured `(Omega2, v1, v3)` with the [`SavitzkyGolay`] filter (the
//!    known initial outputs at t = 0 are the first point of the series).
//! 2. Take theta from the data's `theta` column or, without one, integrate the measured Omega2
//!    from the known theta(0) by the trapezoid rule (see [`ThetaSource`]).
//! 3. At each sample solve the dynamics for `L, D, M_DL` with the known fills
//!    ([`TwinEngineGlider::inverse_hydro`]), and remove the known `K_Omega2 Omega2` from M_DL.
//! 4. Fit the three linear regressions by least squares (the [`LeastSquares`] trait):
//!
//! ```text
//! L    = V^2 K_L0 + V^2 alpha   K_L
//! D    = V^2 K_D0 + V^2 alpha^2 K_D
//! M_DL = V^2 K_M0 + V^2 alpha   K_M
//! ```
//!
//! The regressors are computed from the *measured* outputs and the forces from *estimated*
//! derivatives, so the estimates are biased: by the differentiator's truncation error on clean
//! data, and by the errors in the variables (noise in V, alpha and the derivatives, Klein &
//! Morelli 2006, sec. 5.1) on noisy data. Nothing corrects this here: the Monte Carlo harness
//! measures it.
use crate::std_errors::{colored_covariance_equation_error, sqrt_diag};
use crate::{IdentError, IdentProblem, Identification, LagWindow, LeastSquares, Measurements, SavitzkyGolay};
use glider_model::TwinEngineGlider;
use nalgebra::{DMatrix, DVector, SVector};

/// Where equation error takes the pitch angle from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ThetaSource {
    /// The data's `theta` column when it has one, else [`ThetaSource::Integrated`].
    #[default]
    Auto,
    /// Trapezoid integral of the measured Omega2 from the known theta(0): no extra sensor, but
    /// the noise of Omega2 accumulates as a random walk.
    Integrated,
    /// The data's `theta` column (an error without one).
    Measured,
}

/// The equation-error method and its settings.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct EquationError {
    /// The smoothing differentiator.
    pub differentiator: SavitzkyGolay,
    /// Where theta comes from.
    pub theta: ThetaSource,
    /// Lags of the colored-residual correction.
    pub lags: LagWindow,
}

/// Parameter names of the three regressions.
const NAMES: [[&str; 2]; 3] = [["k_l0", "k_l"], ["k_d0", "k_d"], ["k_m0", "k_m"]];

impl EquationError {
    /// Identifies the six K's from `data`.
    pub fn identify<S: LeastSquares>(
        &self,
        problem: &IdentProblem,
        data: &Measurements,
        solver: &S,
    ) -> Result<Identification, IdentError> {
        data.check_span(problem.t_end)?;
        let y0 = &problem.y0;
        let mut t = Vec::with_capacity(data.len() + 1);
        t.push(0.0);
        t.extend_from_slice(&data.t);
        let series = |j: usize| -> Vec<f64> { std::iter::once(y0[3 + j]).chain(data.y.iter().map(|y| y[j])).collect() };
        let (om, v1, v3) = (series(0), series(1), series(2));
        let d = &self.differentiator;
        let (dom, dv1, dv3) = (d.derivative(&t, &om)?, d.derivative(&t, &v1)?, d.derivative(&t, &v3)?);
        let theta = match (self.theta, &data.theta) {
            (ThetaSource::Auto | ThetaSource::Measured, Some(th)) => th.clone(),
            (ThetaSource::Measured, None) => {
                return Err(IdentError::Invalid {
                    field: "theta",
                    value: data.source.clone(),
                    reason: "the data have no `theta` column".into(),
                });
            }
            _ => {
                let mut th = Vec::with_capacity(data.len());
                let mut acc = y0[2];
                for k in 1..t.len() {
                    acc += 0.5 * (t[k] - t[k - 1]) * (om[k] + om[k - 1]);
                    th.push(acc);
                }
                th
            }
        };
        let accel: Vec<[f64; 3]> = (1..t.len()).map(|k| [dom[k], dv1[k], dv3[k]]).collect();
        self.identify_with_accelerations(problem, data, &theta, &accel, solver)
    }

    /// Steps 3-4 with given pitch angles and accelerations `[Omega2', v1', v3']` at the sample
    /// times (e.g. the exact ones, to separate the differentiator's error from the rest).
    pub fn identify_with_accelerations<S: LeastSquares>(
        &self,
        problem: &IdentProblem,
        data: &Measurements,
        theta: &[f64],
        accel: &[[f64; 3]],
        solver: &S,
    ) -> Result<Identification, IdentError> {
        let n = data.len();
        assert!(theta.len() == n && accel.len() == n, "one theta and one acceleration per sample");
        let fills = problem.fills()?;
        let glider = TwinEngineGlider { vehicle: problem.vehicle, engines: problem.engines, hydro: problem.hydro };
        let mut x = [DMatrix::zeros(n, 2), DMatrix::zeros(n, 2), DMatrix::zeros(n, 2)];
        let mut b = [DVector::zeros(n), DVector::zeros(n), DVector::zeros(n)];
        for k in 0..n {
            let [om, v1, v3] = data.y[k];
            let y = SVector::<f64, 6>::from([0.0, 0.0, theta[k], om, v1, v3]);
            let f = glider.inverse_hydro(&y, fills.fills(data.t[k]), accel[k]);
            let (v_sq, alpha) = (v1 * v1 + v3 * v3, v3.atan2(v1));
            let rows = [[v_sq, v_sq * alpha], [v_sq, v_sq * alpha * alpha], [v_sq, v_sq * alpha]];
            let rhs = [f.lift, f.drag, f.moment - problem.hydro.k_omega2 * om];
            crate::finite::check_row(data, k, &[v_sq, v_sq * alpha * alpha, rhs[0], rhs[1], rhs[2]])?;
            for e in 0..3 {
                x[e][(k, 0)] = rows[e][0];
                x[e][(k, 1)] = rows[e][1];
                b[e][k] = rhs[e];
            }
        }
        let lags = self.lags.lags(n);
        let (mut est, mut se, mut sec) = (vec![], vec![], vec![]);
        let (mut rms, mut sd, mut cost) = ([0.0; 3], [0.0; 3], 0.0);
        for e in 0..3 {
            let sol = solver.solve(&x[e], &b[e], &NAMES[e])?;
            est.extend(sol.x.iter());
            se.extend(sol.std_errors().iter());
            let r: Vec<f64> = sol.residual.iter().copied().collect();
            sec.extend(sqrt_diag(&colored_covariance_equation_error(&x[e], &r, &sol.cov_unscaled, lags)));
            rms[e] = sol.residual_norm / (n as f64).sqrt();
            sd[e] = sol.noise_variance().sqrt();
            cost += 0.5 * sol.residual_norm * sol.residual_norm;
            let fit = [rms[e], sd[e], cost].into_iter().chain(se.iter().copied()).chain(sec.iter().copied());
            crate::finite::check_fit(data, &r, &fit.collect::<Vec<f64>>())?;
        }
        Ok(Identification {
            method: "equation-error",
            names: NAMES.iter().flatten().map(|s| s.to_string()).collect(),
            estimate: est,
            std_error: se,
            std_error_corrected: sec,
            residual_names: ["lift", "drag", "moment"].map(String::from).to_vec(),
            residual_rms: rms.to_vec(),
            noise_sd: sd.to_vec(),
            samples: n,
            iterations: 1,
            converged: true,
            cost,
            lags,
        })
    }
}
