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
//! tenfold (from 1e-3; beyond 1e12 the fit gives up, not converged); accepted steps lower it
//! tenfold, down to 1e-6 and then back to the pure Gauss-Newton step.
//! With [`NoiseWeighting::Estimated`] the noise covariance is re-estimated from the residuals
//! after every accepted step, `R = diag(1/N sum_i v_i v_i^T)` (the relaxation algorithm).
//! Converged: the largest relative step `|dK_j| / max(|K_j|, 1)` is below `step_tol`, or a
//! Gauss-Newton step changes the cost by less than `cost_tol` relative.
//!
//! Standard errors at the estimate: conventional `sqrt(diag M^-1)`, `M = sum_i S_i^T R^-1 S_i`
//! (the Cramer-Rao bound at the estimated R), and the colored-residual sandwich
//! ([`crate::colored_covariance_output_error`]).
use crate::std_errors::sqrt_diag;
use crate::{IdentError, IdentProblem, Identification, LagWindow, LeastSquares, Measurements, ObservedData};
use glider_model::Parameter;
use glider_model::integrate::Dop853;
use lsq_solver::{Budget, LmSettings, LsqError, Residuals, Trial, colored_middle, levenberg_marquardt};
use nalgebra::{DMatrix, DVector};
use sensitivity::{Experiment, InitialState, InitialUnknown, NoiseModel, Sensors};

/// The noise covariance R of the cost.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum NoiseWeighting {
    /// Estimated from the residuals (maximum likelihood with unknown R).
    #[default]
    Estimated,
    /// Known standard deviations of the report's outputs `omega2, v1, v3`.
    Fixed(NoiseModel),
    /// Known standard deviations, one per output of the data, in its order.
    Sigma(Vec<f64>),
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
    /// How the state at t = 0 is defined (the problem's `y0` is the known state, or the
    /// starting point of the estimated initial unknowns; a trim start replaces its attitude
    /// and speed by the steady glide of `fills0` at every iterate).
    pub initial: InitialState,
    /// For a trim start known by its glide-path angle (rad) and speed (m/s) instead of its
    /// fills: the fills at t = 0 (the problem's `fills0` is then only a placeholder) follow
    /// the coefficients at every iterate, with their derivative
    /// (`sensitivity::Experiment::with_trim_glide`).
    pub trim_glide: Option<(f64, f64)>,
    /// Whether the depth at t = 0 (`y0`'s z) is known; otherwise, when depth is an output,
    /// `depth0` is estimated per experiment.
    pub depth0_known: bool,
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
    /// The initial state is known and the depth offset estimated (when depth is an output).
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
            initial: InitialState::Known,
            trim_glide: None,
            depth0_known: false,
        }
    }
}

/// Outputs and sensitivities at the data times for one value of the unknowns, all
/// experiments in order.
struct Eval {
    /// Residuals `z - y`, one vector of the outputs per sample.
    resid: Vec<Vec<f64>>,
    /// `dy/d(unknowns)` per sample (outputs x all unknowns).
    sens: Vec<DMatrix<f64>>,
}

/// The unknowns of a joint fit: the parameters, then each experiment's initial-state unknowns.
struct Layout {
    /// Per experiment: its unknowns and the index of the first in the vector of all.
    blocks: Vec<(Vec<InitialUnknown>, usize)>,
    total: usize,
}

impl OutputError {
    /// Identifies the parameters from the outputs `omega2, v1, v3` of `data`, starting from
    /// the problem's values.
    pub fn identify<S: LeastSquares>(
        &self,
        problem: &IdentProblem,
        data: &Measurements,
        solver: &S,
    ) -> Result<Identification, IdentError> {
        self.identify_observed(&[(problem.clone(), ObservedData::from(data))], solver)
    }

    /// Identifies the parameters jointly from several experiments (each its problem and its
    /// data, all with the same outputs), starting from the first problem's values of the
    /// parameters and each problem's `y0` for its initial-state unknowns. The estimates are
    /// the parameters, then each experiment's unknowns (`depth0`, `omega2_0`, `v1_0`, `v3_0`,
    /// `theta_0`; suffixed `[k]` for experiment k when there are several).
    pub fn identify_observed<S: LeastSquares>(
        &self,
        experiments: &[(IdentProblem, ObservedData)],
        solver: &S,
    ) -> Result<Identification, IdentError> {
        let Some((first, first_data)) = experiments.first() else {
            return Err(IdentError::Invalid {
                field: "experiments",
                value: "0".into(),
                reason: "give at least one".into(),
            });
        };
        let outputs = first_data.outputs.clone();
        for (p, d) in experiments {
            d.check_span(p.t_end)?;
            if d.outputs != outputs {
                return Err(IdentError::Invalid {
                    field: "outputs",
                    value: format!("{} has {}", d.source, d.outputs),
                    reason: format!("every experiment of a joint fit must measure the same outputs ({outputs})"),
                });
            }
        }
        let m = outputs.outputs().len();
        if let NoiseWeighting::Sigma(s) = &self.noise {
            Sensors::new(outputs.clone(), s)?;
        }
        if matches!(self.noise, NoiseWeighting::Fixed(_)) && !outputs.is_report() {
            return Err(IdentError::Invalid {
                field: "noise",
                value: "three values for omega2, v1, v3".into(),
                reason: format!("the data measure {outputs}: give one standard deviation per output"),
            });
        }
        let params = &self.parameters;
        let layout = self.layout(experiments, &outputs)?;
        let names = self.names(&layout, experiments.len());
        let name_refs: Vec<&str> = names.iter().map(String::as_str).collect();
        let n: usize = experiments.iter().map(|(_, d)| d.len()).sum();
        if m * n < layout.total {
            return Err(IdentError::Invalid {
                field: "samples",
                value: n.to_string(),
                reason: format!(
                    "{} unknowns need at least {} samples of {m} outputs",
                    layout.total,
                    layout.total.div_ceil(m)
                ),
            });
        }
        // Far from the optimum the steps need no 1e-10 accuracy: iterate at a tolerance 1e3
        // looser (about 2.4x fewer steps for this 8th-order method) until the relative step
        // falls below 1e-3, then switch to the full tolerance; convergence is only declared
        // at the full tolerance.
        let fine = Dop853::new(self.rtol, self.atol)?;
        let coarse =
            Dop853::new((self.rtol * 1e3).min(1e-7).max(self.rtol), (self.atol * 1e3).min(1e-9).max(self.atol))?;
        let fine_mode = coarse == fine;
        let integrator = if fine_mode { fine } else { coarse };
        let mut k: Vec<f64> = params.iter().map(|p| p.get(&first.vehicle, &first.hydro)).collect();
        for ((problem, _), (unknowns, _)) in experiments.iter().zip(&layout.blocks) {
            k.extend(unknowns.iter().map(|u| problem.y0[u.state_index()]));
        }
        debug_assert_eq!(k.len(), layout.total);
        let scale: Vec<f64> = k.iter().map(|v| v.abs().max(1.0)).collect();
        let floor = noise_floor(experiments, m);
        let ev = self.evaluate(experiments, &layout, &k, &integrator)?;
        let r = self.covariance(&ev.resid, &floor);
        crate::finite::check_residuals(experiments, &ev.resid, &r)?;
        let mut fit = Fit { method: self, experiments, layout: &layout, scale, floor, r, fine, integrator, fine_mode };
        let settings = LmSettings { budget: Budget::Steps(self.max_iterations), column_floor: None };
        let out = levenberg_marquardt(&mut fit, solver, &name_refs, k, ev, &settings)?;
        let (converged, iterations) = (out.converged(), out.steps);
        let (k, mut ev, mut cost) = (out.x, out.eval, out.cost);
        let Fit { mut r, floor, fine_mode, .. } = fit;
        if !fine_mode {
            // Stopped before reaching the full tolerance: the statistics use it all the same.
            ev = self.evaluate(experiments, &layout, &k, &fine)?;
            r = self.covariance(&ev.resid, &floor);
            cost = cost_of(&ev.resid, &r);
        }
        // Statistics at the estimate.
        let (a, _) = weighted_system(&ev, &r);
        let sol = solver.solve(&a, &DVector::zeros(a.nrows()), &name_refs)?;
        let m_inv = sol.cov_unscaled;
        let rinv: Vec<f64> = r.iter().map(|x| 1.0 / x).collect();
        let weighted: Vec<DMatrix<f64>> =
            ev.sens.iter().map(|s| DMatrix::from_fn(m, layout.total, |row, c| s[(row, c)] * rinv[row])).collect();
        // The residuals' autocorrelation within each experiment (never across two).
        let mut middle = DMatrix::zeros(layout.total, layout.total);
        let mut offset = 0;
        let mut lags = 0;
        for (_, d) in experiments {
            let l = self.lags.lags(d.len());
            lags = lags.max(l);
            let resid: Vec<DVector<f64>> =
                ev.resid[offset..offset + d.len()].iter().map(|v| DVector::from_column_slice(v)).collect();
            middle += colored_middle(&weighted[offset..offset + d.len()], &resid, l);
            offset += d.len();
        }
        let corrected = &m_inv * middle * &m_inv;
        let rms: Vec<f64> =
            (0..m).map(|j| (ev.resid.iter().map(|v| v[j] * v[j]).sum::<f64>() / n as f64).sqrt()).collect();
        Ok(Identification {
            method: "output-error",
            names,
            estimate: k,
            std_error: sqrt_diag(&m_inv),
            std_error_corrected: sqrt_diag(&corrected),
            residual_names: outputs.names().iter().map(|s| s.to_string()).collect(),
            residual_rms: rms,
            noise_sd: r.iter().map(|x| x.sqrt()).collect(),
            samples: n,
            iterations,
            converged,
            cost,
            lags,
        })
    }

    /// The experiment that evaluates one problem's outputs and sensitivities.
    fn experiment(
        &self,
        problem: &IdentProblem,
        outputs: &glider_model::OutputSet,
        integrator: &Dop853,
    ) -> Result<Experiment<Dop853>, IdentError> {
        let sensors = Sensors::new(outputs.clone(), &vec![1.0; outputs.outputs().len()])?;
        // No information is accumulated (sample interval beyond the end): only the history.
        Ok(Experiment::new(problem.vehicle, problem.hydro, problem.engines)
            .with_parameters(&self.parameters)?
            .with_sensors(sensors)?
            .with_initial_state(self.initial)?
            .with_trim_glide(self.trim_glide)?
            .with_depth0_known(self.depth0_known)
            .with_sample_interval(2.0 * problem.t_end)?
            .with_integrator(*integrator))
    }

    fn layout(
        &self,
        experiments: &[(IdentProblem, ObservedData)],
        outputs: &glider_model::OutputSet,
    ) -> Result<Layout, IdentError> {
        let mut total = self.parameters.len();
        let mut blocks = Vec::new();
        for (p, _) in experiments {
            let unknowns = self.experiment(p, outputs, &Dop853::new(self.rtol, self.atol)?)?.unknowns();
            blocks.push((unknowns.clone(), total));
            total += unknowns.len();
        }
        Ok(Layout { blocks, total })
    }

    fn names(&self, layout: &Layout, count: usize) -> Vec<String> {
        let mut names: Vec<String> = self.parameters.iter().map(|p| p.name().to_string()).collect();
        for (e, (unknowns, _)) in layout.blocks.iter().enumerate() {
            names.extend(
                unknowns.iter().map(
                    |u| {
                        if count > 1 { format!("{}[{}]", u.name(), e + 1) } else { u.name().to_string() }
                    },
                ),
            );
        }
        names
    }

    /// Residuals and sensitivities at the unknowns `k`.
    fn evaluate(
        &self,
        experiments: &[(IdentProblem, ObservedData)],
        layout: &Layout,
        k: &[f64],
        integrator: &Dop853,
    ) -> Result<Eval, IdentError> {
        let np = self.parameters.len();
        let mut ev = Eval { resid: Vec::new(), sens: Vec::new() };
        for ((problem, data), (unknowns, at)) in experiments.iter().zip(&layout.blocks) {
            let (mut vehicle, mut hydro) = (problem.vehicle, problem.hydro);
            for (p, &x) in self.parameters.iter().zip(k) {
                *p.slot(&mut vehicle, &mut hydro) = x;
            }
            let mut y0 = problem.y0;
            for (j, u) in unknowns.iter().enumerate() {
                y0[u.state_index()] = k[at + j];
            }
            let p = IdentProblem { vehicle, hydro, ..problem.clone() };
            let exp = self.experiment(&p, &data.outputs, integrator)?;
            let hist = exp.history(&problem.schedule, &y0, problem.fills0, problem.t_end, &data.t)?;
            for (h, z) in hist.into_iter().zip(&data.y) {
                ev.resid.push(z.iter().zip(&h.outputs).map(|(z, y)| z - y).collect());
                let mut s = DMatrix::zeros(z.len(), layout.total);
                for r in 0..z.len() {
                    for c in 0..np {
                        s[(r, c)] = h.sens[(r, c)];
                    }
                    for j in 0..unknowns.len() {
                        s[(r, at + j)] = h.sens[(r, np + j)];
                    }
                }
                ev.sens.push(s);
            }
        }
        Ok(ev)
    }

    /// The diagonal of R: fixed, or the mean squared residuals (not below `floor`).
    fn covariance(&self, resid: &[Vec<f64>], floor: &[f64]) -> Vec<f64> {
        match &self.noise {
            NoiseWeighting::Fixed(m) => m.sigma().map(|s| s * s).to_vec(),
            NoiseWeighting::Sigma(s) => s.iter().map(|s| s * s).collect(),
            NoiseWeighting::Estimated => (0..floor.len())
                .map(|j| (resid.iter().map(|v| v[j] * v[j]).sum::<f64>() / resid.len() as f64).max(floor[j]))
                .collect(),
        }
    }
}

/// Output error as a problem of the generic Levenberg-Marquardt loop: the experiments, the
/// noise covariance R (re-estimated at every accepted point unless it is known) and the
/// integrator, coarse until the relative step falls below 1e-3 and fine from then on.
struct Fit<'a> {
    method: &'a OutputError,
    experiments: &'a [(IdentProblem, ObservedData)],
    layout: &'a Layout,
    /// max(|K_j|, 1) at the start: the scale of the relative step.
    scale: Vec<f64>,
    /// Smallest variance of an estimated R ([`noise_floor`]).
    floor: Vec<f64>,
    /// The diagonal of R.
    r: Vec<f64>,
    fine: Dop853,
    integrator: Dop853,
    /// Whether the integrator is the fine one.
    fine_mode: bool,
}

impl Fit<'_> {
    /// The largest relative step `|dK_j| / max(|K_j|, 1)`.
    fn rel_step(&self, step: &DVector<f64>) -> f64 {
        step.iter().zip(&self.scale).map(|(s, c)| (s / c).abs()).fold(0.0, f64::max)
    }
}

impl Residuals for Fit<'_> {
    type Eval = Eval;
    type Error = IdentError;

    fn system(&mut self, _: &[f64], ev: &Eval) -> Result<(DMatrix<f64>, DVector<f64>), IdentError> {
        Ok(weighted_system(ev, &self.r))
    }

    fn evaluate(&mut self, k: &[f64]) -> Option<Eval> {
        self.method.evaluate(self.experiments, self.layout, k, &self.integrator).ok()
    }

    fn cost(&self, ev: &Eval) -> f64 {
        cost_of(&ev.resid, &self.r)
    }

    /// A Gauss-Newton step below the step tolerance changes the cost by less than its
    /// rounding: it is accepted whichever way the rounding went (otherwise the damping would
    /// grow on noise, and two solvers agreeing to 1e-12 could stop apart).
    fn accept(&self, t: &Trial<'_>) -> bool {
        let negligible = t.lambda == 0.0 && self.rel_step(t.step) < self.method.step_tol;
        t.trial_cost.is_finite() && (t.trial_cost <= t.cost || negligible)
    }

    /// Re-estimates R; in coarse mode switches to the fine integrator once the relative step
    /// is below 1e-3 (convergence is only declared at the full tolerance); in fine mode the
    /// fit has converged when the relative step is below `step_tol` or a Gauss-Newton step
    /// changes the cost by less than `cost_tol` relative.
    fn accepted(&mut self, t: &Trial<'_>, ev: Eval) -> Result<(Eval, bool), IdentError> {
        let rel_step = self.rel_step(t.step);
        let rel_cost = if t.cost > 0.0 { (t.cost - t.trial_cost) / t.cost } else { 0.0 };
        let gauss_newton = t.lambda == 0.0;
        self.r = self.method.covariance(&ev.resid, &self.floor);
        if !self.fine_mode {
            if rel_step < 1e-3 {
                self.fine_mode = true;
                self.integrator = self.fine;
                let ev = self.method.evaluate(self.experiments, self.layout, t.next, &self.integrator)?;
                self.r = self.method.covariance(&ev.resid, &self.floor);
                return Ok((ev, false));
            }
            return Ok((ev, false));
        }
        Ok((ev, rel_step < self.method.step_tol || (gauss_newton && rel_cost < self.method.cost_tol)))
    }

    fn step_error(&self, e: LsqError) -> IdentError {
        e.into()
    }
}

/// Smallest variance an estimated R may take: (1e-14 rms(z_j))^2, so that noiseless data keep
/// finite weights with the outputs' relative scales.
fn noise_floor(experiments: &[(IdentProblem, ObservedData)], m: usize) -> Vec<f64> {
    let n: usize = experiments.iter().map(|(_, d)| d.len()).sum();
    (0..m)
        .map(|j| {
            let ms = experiments.iter().flat_map(|(_, d)| d.y.iter().map(move |y| y[j] * y[j])).sum::<f64>() / n as f64;
            (1e-28 * ms).max(f64::MIN_POSITIVE)
        })
        .collect()
}

fn cost_of(resid: &[Vec<f64>], r: &[f64]) -> f64 {
    0.5 * resid.iter().map(|v| v.iter().zip(r).map(|(x, r)| x * x / r).sum::<f64>()).sum::<f64>()
}

/// `A = R^-1/2 S` (m N x P) and `b = R^-1/2 v`.
fn weighted_system(ev: &Eval, r: &[f64]) -> (DMatrix<f64>, DVector<f64>) {
    let m = r.len();
    let n = ev.resid.len();
    let np = ev.sens[0].ncols();
    let w: Vec<f64> = r.iter().map(|x| 1.0 / x.sqrt()).collect();
    let a = DMatrix::from_fn(m * n, np, |row, c| ev.sens[row / m][(row % m, c)] * w[row % m]);
    let b = DVector::from_fn(m * n, |row, _| ev.resid[row / m][row % m] * w[row % m]);
    (a, b)
}
