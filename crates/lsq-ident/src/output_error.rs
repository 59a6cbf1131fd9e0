//! Output-error identification: maximum likelihood by Gauss-Newton with a Levenberg-Marquardt
//! safeguard on the simulated outputs (Klein & Morelli 2006, sec. 6.2; Marquardt 1963,
//! *J. SIAM* 11).
//!
//! The cost is `J(K) = 1/2 sum_i v_i^T R^-1 v_i` with the residuals `v_i = z_i - y(t_i; K)` of
//! the outputs `(Omega2, v1, v3)` at the data times. The outputs and their exact sensitivities
//! `S_i = dy(t_i)/dK` come from the sensitivity crate's exact propagation
//! ([`Experiment::history`]; closed-form variational equations for the K's). Each step solves
//!
//! ```text
//! min | [ R^-1/2 S ; sqrt(lambda) D ] dK - [ R^-1/2 v ; 0 ] |,   D = diag of the column norms
//! ```
//!
//! by the [`LeastSquares`] trait (the Gauss-Newton step for lambda = 0, Marquardt's scaled
//! damping otherwise). A step that does not lower the cost is retried with lambda raised
//! tenfold (from 1e-3); accepted steps lower it tenfold, back to the pure Gauss-Newton step.
//! With [`NoiseWeighting::Estimated`] the noise covariance is re-estimated from the residuals
//! after every accepted step, `R = diag(1/N sum_i v_i v_i^T)` (the relaxation algorithm).
//! Converged: the largest relative step `|dK_j| / max(|K_j|, 1)` is below `step_tol`, or a
//! Gauss-Newton step changes the cost by less than `cost_tol` relative.
//!
//! Standard errors at the estimate: conventional `sqrt(diag M^-1)`, `M = sum_i S_i^T R^-1 S_i`
//! (the Cramer-Rao bound at the estimated R), and the colored-residual sandwich
//! ([`crate::colored_covariance_output_error`]).
use crate::std_errors::{colored_covariance_output_error, sqrt_diag};
use crate::{IdentError, IdentProblem, Identification, LagWindow, LeastSquares, Measurements};
use glider_model::Parameter;
use glider_model::integrate::Dop853;
use nalgebra::{DMatrix, DVector};
use sensitivity::{Experiment, NoiseModel};

/// The noise covariance R of the cost.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum NoiseWeighting {
    /// Estimated from the residuals (maximum likelihood with unknown R).
    #[default]
    Estimated,
    /// Known standard deviations.
    Fixed(NoiseModel),
}

/// The output-error method and its settings.
#[derive(Debug, Clone, PartialEq)]
pub struct OutputError {
    /// The parameters to estimate (the others keep the problem's values).
    pub parameters: Vec<Parameter>,
    /// Relative tolerance of the integration of outputs and sensitivities.
    pub rtol: f64,
    /// Absolute tolerance of the integration.
    pub atol: f64,
    /// The most Gauss-Newton iterations.
    pub max_iterations: usize,
    /// Convergence: largest relative step.
    pub step_tol: f64,
    /// Convergence: relative cost change of a Gauss-Newton step.
    pub cost_tol: f64,
    /// The noise covariance of the cost.
    pub noise: NoiseWeighting,
    /// Lags of the colored-residual correction.
    pub lags: LagWindow,
}

impl Default for OutputError {
    /// The six K's; rtol 1e-10, atol 1e-12; at most 50 iterations; step_tol 1e-6,
    /// cost_tol 1e-12; R estimated; automatic lags.
    ///
    /// Measured on the report's 250-s experiment (noiseless data simulated at rtol 1e-13,
    /// start 20 % off): rtol 1e-9 leaves a scaled error of 2.4e-8, 1e-10 gives 2.2e-9 and
    /// 1e-11 gives 1.1e-10, each decade costing about 40 % more integration work. So 1e-10 is
    /// the loosest tolerance that meets 1e-8 with a margin. Gauss-Newton converges
    /// quadratically on noiseless data and with a contraction of about 1e-2 per iteration on
    /// noisy data, so a last step below 1e-6 leaves an optimisation error near 1e-8 of
    /// max(|K|, 1), far below the statistical spread (about 1e-2 of it for the default noise).
    fn default() -> Self {
        Self {
            parameters: Parameter::SIX.to_vec(),
            rtol: 1e-10,
            atol: 1e-12,
            max_iterations: 50,
            step_tol: 1e-6,
            cost_tol: 1e-12,
            noise: NoiseWeighting::Estimated,
            lags: LagWindow::Auto,
        }
    }
}

/// Outputs and sensitivities at the data times for one value of the parameters.
struct Eval {
    resid: Vec<[f64; 3]>,
    sens: Vec<DMatrix<f64>>,
}

impl OutputError {
    /// Identifies the parameters from `data`, starting from the problem's values.
    pub fn identify<S: LeastSquares>(
        &self,
        problem: &IdentProblem,
        data: &Measurements,
        solver: &S,
    ) -> Result<Identification, IdentError> {
        data.check_span(problem.t_end)?;
        let params = &self.parameters;
        let names: Vec<String> = params.iter().map(|p| p.name().to_string()).collect();
        let name_refs: Vec<&str> = names.iter().map(String::as_str).collect();
        let np = params.len();
        let n = data.len();
        if 3 * n < np {
            return Err(IdentError::Invalid {
                field: "samples",
                value: n.to_string(),
                reason: format!("{np} parameters need at least {} samples", np.div_ceil(3)),
            });
        }
        // Far from the optimum the steps need no 1e-10 accuracy: iterate at a tolerance 1e3
        // looser (about 2.4x fewer steps for this 8th-order method) until the relative step
        // falls below 1e-3, then switch to the full tolerance; convergence is only declared
        // at the full tolerance.
        let fine = Dop853::new(self.rtol, self.atol)?;
        let coarse =
            Dop853::new((self.rtol * 1e3).min(1e-7).max(self.rtol), (self.atol * 1e3).min(1e-9).max(self.atol))?;
        let mut fine_mode = coarse == fine;
        let mut integrator = if fine_mode { fine } else { coarse };
        let mut k: Vec<f64> = params.iter().map(|p| p.get(&problem.vehicle, &problem.hydro)).collect();
        let scale: Vec<f64> = k.iter().map(|v| v.abs().max(1.0)).collect();
        let floor = noise_floor(data);
        let mut ev = self.evaluate(problem, data, &k, &integrator)?;
        let mut r = self.covariance(&ev.resid, &floor);
        crate::finite::check_residuals(data, &ev.resid, &r)?;
        let mut cost = cost_of(&ev.resid, &r);
        let (mut lambda, mut iterations, mut converged) = (0.0_f64, 0usize, false);
        'outer: while iterations < self.max_iterations {
            iterations += 1;
            let (a, b) = weighted_system(&ev, &r);
            let d: Vec<f64> = a.column_iter().map(|c| c.norm()).collect();
            loop {
                let step = damped_step(solver, &a, &b, &d, lambda, &name_refs)?;
                let trial: Vec<f64> = k.iter().zip(step.iter()).map(|(x, s)| x + s).collect();
                let next = self.evaluate(problem, data, &trial, &integrator).ok();
                let trial_cost = next.as_ref().map_or(f64::INFINITY, |e| cost_of(&e.resid, &r));
                let rel_step = step.iter().zip(&scale).map(|(s, c)| (s / c).abs()).fold(0.0, f64::max);
                // A Gauss-Newton step below the step tolerance changes the cost by less than its
                // rounding: accept it whichever way the rounding went (otherwise the damping
                // would grow on noise, and two solvers agreeing to 1e-12 could stop apart).
                let negligible = lambda == 0.0 && rel_step < self.step_tol;
                if trial_cost.is_finite() && (trial_cost <= cost || negligible) {
                    let rel_cost = if cost > 0.0 { (cost - trial_cost) / cost } else { 0.0 };
                    let gauss_newton = lambda == 0.0;
                    k = trial;
                    ev = next.expect("a finite cost comes from an evaluation");
                    lambda = if lambda > 1e-6 { lambda / 10.0 } else { 0.0 };
                    r = self.covariance(&ev.resid, &floor);
                    cost = cost_of(&ev.resid, &r);
                    if !fine_mode {
                        if rel_step < 1e-3 {
                            fine_mode = true;
                            integrator = fine;
                            ev = self.evaluate(problem, data, &k, &integrator)?;
                            r = self.covariance(&ev.resid, &floor);
                            cost = cost_of(&ev.resid, &r);
                        }
                        break;
                    }
                    if rel_step < self.step_tol || (gauss_newton && rel_cost < self.cost_tol) {
                        converged = true;
                        break 'outer;
                    }
                    break;
                }
                lambda = if lambda == 0.0 { 1e-3 } else { lambda * 10.0 };
                if lambda > 1e12 {
                    break 'outer;
                }
            }
        }
        if !fine_mode {
            // Stopped before reaching the full tolerance: the statistics use it all the same.
            ev = self.evaluate(problem, data, &k, &fine)?;
            r = self.covariance(&ev.resid, &floor);
            cost = cost_of(&ev.resid, &r);
        }
        // Statistics at the estimate.
        let (a, _) = weighted_system(&ev, &r);
        let sol = solver.solve(&a, &DVector::zeros(a.nrows()), &name_refs)?;
        let m_inv = sol.cov_unscaled;
        let rinv: [f64; 3] = std::array::from_fn(|j| 1.0 / r[j]);
        let weighted: Vec<DMatrix<f64>> =
            ev.sens.iter().map(|s| DMatrix::from_fn(3, np, |row, c| s[(row, c)] * rinv[row])).collect();
        let lags = self.lags.lags(n);
        let corrected = colored_covariance_output_error(&weighted, &ev.resid, &m_inv, lags);
        let rms: [f64; 3] =
            std::array::from_fn(|j| (ev.resid.iter().map(|v| v[j] * v[j]).sum::<f64>() / n as f64).sqrt());
        Ok(Identification {
            method: "output-error",
            names,
            estimate: k,
            std_error: sqrt_diag(&m_inv),
            std_error_corrected: sqrt_diag(&corrected),
            residual_names: ["omega2", "v1", "v3"],
            residual_rms: rms,
            noise_sd: r.map(f64::sqrt),
            samples: n,
            iterations,
            converged,
            cost,
            lags,
        })
    }

    /// Residuals and sensitivities at the parameter values `k`.
    fn evaluate(
        &self,
        problem: &IdentProblem,
        data: &Measurements,
        k: &[f64],
        integrator: &Dop853,
    ) -> Result<Eval, IdentError> {
        let (mut vehicle, mut hydro) = (problem.vehicle, problem.hydro);
        for (p, &x) in self.parameters.iter().zip(k) {
            *p.slot(&mut vehicle, &mut hydro) = x;
        }
        // No information is accumulated (sample interval beyond the end): only the history.
        let exp = Experiment::new(vehicle, hydro, problem.engines)
            .with_parameters(&self.parameters)?
            .with_sample_interval(2.0 * problem.t_end)?
            .with_integrator(*integrator);
        let hist = exp.history(&problem.schedule, &problem.y0, problem.fills0, problem.t_end, &data.t)?;
        let resid = hist.iter().zip(&data.y).map(|(h, z)| [z[0] - h.state[3], z[1] - h.state[4], z[2] - h.state[5]]);
        Ok(Eval { resid: resid.collect(), sens: hist.into_iter().map(|h| h.sens).collect() })
    }

    /// The diagonal of R: fixed, or the mean squared residuals (not below `floor`).
    fn covariance(&self, resid: &[[f64; 3]], floor: &[f64; 3]) -> [f64; 3] {
        match self.noise {
            NoiseWeighting::Fixed(m) => m.sigma().map(|s| s * s),
            NoiseWeighting::Estimated => std::array::from_fn(|j| {
                (resid.iter().map(|v| v[j] * v[j]).sum::<f64>() / resid.len() as f64).max(floor[j])
            }),
        }
    }
}

/// Smallest variance an estimated R may take: (1e-14 rms(z_j))^2, so that noiseless data keep
/// finite weights with the outputs' relative scales.
fn noise_floor(data: &Measurements) -> [f64; 3] {
    std::array::from_fn(|j| {
        let ms = data.y.iter().map(|y| y[j] * y[j]).sum::<f64>() / data.len() as f64;
        (1e-28 * ms).max(f64::MIN_POSITIVE)
    })
}

fn cost_of(resid: &[[f64; 3]], r: &[f64; 3]) -> f64 {
    0.5 * resid.iter().map(|v| (0..3).map(|j| v[j] * v[j] / r[j]).sum::<f64>()).sum::<f64>()
}

/// `A = R^-1/2 S` (3N x P) and `b = R^-1/2 v`.
fn weighted_system(ev: &Eval, r: &[f64; 3]) -> (DMatrix<f64>, DVector<f64>) {
    let n = ev.resid.len();
    let np = ev.sens[0].ncols();
    let w: [f64; 3] = r.map(|x| 1.0 / x.sqrt());
    let a = DMatrix::from_fn(3 * n, np, |row, c| ev.sens[row / 3][(row % 3, c)] * w[row % 3]);
    let b = DVector::from_fn(3 * n, |row, _| ev.resid[row / 3][row % 3] * w[row % 3]);
    (a, b)
}

/// The Gauss-Newton (lambda = 0) or Marquardt-damped step.
fn damped_step<S: LeastSquares>(
    solver: &S,
    a: &DMatrix<f64>,
    b: &DVector<f64>,
    d: &[f64],
    lambda: f64,
    names: &[&str],
) -> Result<DVector<f64>, IdentError> {
    if lambda == 0.0 {
        return Ok(solver.solve(a, b, names)?.x);
    }
    let (m, np) = a.shape();
    let mut aa = DMatrix::zeros(m + np, np);
    aa.rows_mut(0, m).copy_from(a);
    let mut bb = DVector::zeros(m + np);
    bb.rows_mut(0, m).copy_from(b);
    for j in 0..np {
        aa[(m + j, j)] = lambda.sqrt() * d[j];
    }
    Ok(solver.solve(&aa, &bb, names)?.x)
}
