//! Output-error identification of the full Slocum model: Levenberg-Marquardt on the residuals
//! of the pitch, the depth and (where the log has it) the ADCP speed through water at the
//! samples of the depth window, each weighted by its noise, with the model's exact
//! sensitivities.
//!
//! The noise of each output is estimated from its residuals (the maximum-likelihood estimate of
//! a diagonal noise covariance, relaxed in rounds: fit, re-estimate, fit again, until the noise
//! changes by less than 1e-3 relative) unless given. Standard errors: the conventional
//! M^-1 with M = sum_i S_i^T R^-1 S_i, and the one corrected for colored residuals (the
//! Newey-West weighted residual-autocorrelation sandwich of Morelli & Klein, summed over each
//! run of fitted samples), which is the honest one: the depth residual integrates the water's
//! vertical velocity and the pitch residual carries unmodelled turbulence, neither is white.
use super::equations::{THETA, V1, V3, Z};
use super::flight::{Flown, Logged, Plan, fly_dyn};
use super::vehicle::{RigidParam, SlocumVehicle};
use crate::FlightError;
use crate::log::FlightLog;
use crate::ode::Integration;
use crate::problem::identifiability;
use lsq_solver::{
    Budget, LagWindow, LeastSquares, LmSettings, LsqError, Residuals, Trial, colored_middle, levenberg_marquardt,
};
use nalgebra::{DMatrix, DVector};

/// An observed output.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Output {
    /// Pitch (rad).
    Pitch,
    /// Depth (m): the hydrostatic p / (rho0 g) of the logged pressure.
    Depth,
    /// Speed through water from an ADCP (m/s), at the samples that have one.
    Speed,
    /// Vertical speed (m/s, positive up), observed as the central difference of the depth (the
    /// output of the steady and the forced dynamic fits).
    W,
}

/// A name that is not an output of the Slocum model.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("`{0}` is not an output of the Slocum model (pitch, depth, speed, w)")]
pub struct UnknownOutput(pub String);

impl std::str::FromStr for Output {
    type Err = UnknownOutput;
    /// `pitch` (or `theta`), `depth`, `speed`, `w`.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim() {
            "pitch" | "theta" => Ok(Self::Pitch),
            "depth" => Ok(Self::Depth),
            "speed" => Ok(Self::Speed),
            "w" => Ok(Self::W),
            other => Err(UnknownOutput(other.into())),
        }
    }
}

impl Output {
    /// Its name in reports.
    pub fn name(self) -> &'static str {
        match self {
            Self::Pitch => "pitch",
            Self::Depth => "depth",
            Self::Speed => "speed",
            Self::W => "w",
        }
    }

    /// Its unit.
    pub fn unit(self) -> &'static str {
        match self {
            Self::Pitch => "rad",
            Self::Depth => "m",
            Self::Speed | Self::W => "m/s",
        }
    }

    /// The starting noise (1 deg, 0.5 m, 0.03 m/s).
    fn default_noise(self) -> f64 {
        match self {
            Self::Pitch => 1f64.to_radians(),
            Self::Depth => 0.5,
            Self::Speed => 0.03,
            Self::W => 0.01,
        }
    }
}

/// What to identify and how.
#[derive(Debug, Clone, PartialEq)]
pub struct RigidConfig {
    /// The parameters to estimate (the others keep the vehicle file's values).
    pub estimate: Vec<RigidParam>,
    /// Depth window of the fitted samples (m).
    pub window: (f64, f64),
    /// Depth above which the glider is not modelled (m).
    pub surface_m: f64,
    /// Reference density of the hydrostatic depth p / (rho0 g) (kg/m^3; the steady fit's).
    pub rho0: f64,
    /// The outputs fitted (the speed only when the log has an ADCP column).
    pub outputs: Vec<Output>,
    /// Fixed noise standard deviations, one per output (default: estimated).
    pub noise: Option<Vec<f64>>,
    /// The integrator.
    pub integration: Integration,
    /// Most trials per round.
    pub max_iterations: usize,
    /// Lags of the colored-residual correction.
    pub lags: LagWindow,
}

impl Default for RigidConfig {
    fn default() -> Self {
        Self {
            estimate: RigidParam::DEFAULT.to_vec(),
            window: (10.0, 35.0),
            surface_m: 0.5,
            rho0: 1004.0,
            outputs: vec![Output::Pitch, Output::Depth],
            noise: None,
            integration: Integration::default(),
            max_iterations: 200,
            lags: LagWindow::Auto,
        }
    }
}

/// One estimated parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct RigidEstimate {
    /// Which.
    pub param: RigidParam,
    /// Starting value.
    pub initial: f64,
    /// Estimate.
    pub value: f64,
    /// Conventional standard error sqrt((M^-1)_jj).
    pub std_error: f64,
    /// Standard error corrected for colored residuals.
    pub std_error_corrected: f64,
}

/// Misfit of one output.
#[derive(Debug, Clone, PartialEq)]
pub struct OutputMisfit {
    /// Which.
    pub output: Output,
    /// Samples fitted.
    pub samples: usize,
    /// rms of observed - model (rad, m, m/s).
    pub rms: f64,
    /// The noise standard deviation of the weights.
    pub noise: f64,
}

/// The identification's result.
#[derive(Debug, Clone)]
pub struct RigidFit {
    /// The vehicle at the estimate.
    pub vehicle: SlocumVehicle,
    /// The estimates.
    pub estimates: Vec<RigidEstimate>,
    /// Correlations of the estimates (from the corrected covariance).
    pub correlation: DMatrix<f64>,
    /// Misfit per output.
    pub misfit: Vec<OutputMisfit>,
    /// The flight at the estimate along the whole log.
    pub flown: Flown,
    /// The stretches flown.
    pub plan: Plan,
    /// The depth window of the fitted samples (m).
    pub window: (f64, f64),
    /// The reference density of the observed depth p / (rho0 g) (kg/m^3).
    pub rho0: f64,
    /// Trials of Levenberg-Marquardt, over all rounds.
    pub iterations: usize,
    /// Noise re-estimation rounds.
    pub rounds: usize,
    /// Notes (stretches without trim, a poorly conditioned information matrix).
    pub warnings: Vec<String>,
}

/// The samples of one output: (sample, observed value).
type Rows = Vec<(usize, f64)>;

struct Problem<'a> {
    vehicle: SlocumVehicle,
    config: &'a RigidConfig,
    logged: &'a Logged,
    plan: &'a Plan,
    /// Per output: its rows.
    rows: Vec<(Output, Rows)>,
    sigma: Vec<f64>,
}

impl Problem<'_> {
    fn vehicle_at(&self, x: &[f64]) -> Option<SlocumVehicle> {
        let mut v = self.vehicle;
        for (&q, &value) in self.config.estimate.iter().zip(x) {
            v = v.with(q, value)?;
        }
        Some(v)
    }

    fn fly(&self, v: &SlocumVehicle, jac: bool) -> Result<Flown, FlightError> {
        let wrt: &[RigidParam] = if jac { &self.config.estimate } else { &[] };
        fly_dyn(v, self.logged, self.plan, wrt, self.config.integration)
    }

    /// The model's value of `output` at sample `i` and, with sensitivities, its gradient.
    fn model(flown: &Flown, output: Output, i: usize) -> Option<(f64, Vec<f64>)> {
        let y = flown.state[i]?;
        Some(match output {
            Output::Pitch => (y[THETA], flown.state_sens(i, THETA).to_vec()),
            Output::Depth => (y[Z], flown.state_sens(i, Z).to_vec()),
            Output::Speed => (y[V1].hypot(y[V3]), flown.speed_sens(i)),
            Output::W => {
                let (s, c) = y[THETA].sin_cos();
                let (d1, d3, dt) = (flown.state_sens(i, V1), flown.state_sens(i, V3), flown.state_sens(i, THETA));
                let grad =
                    (0..flown.columns).map(|j| d1[j] * s - d3[j] * c + (y[V1] * c + y[V3] * s) * dt[j]).collect();
                (y[V1] * s - y[V3] * c, grad)
            }
        })
    }

    /// Weighted residuals (observed - model) / sigma and, with `jac`, the weighted Jacobian of
    /// the model.
    fn residuals(&self, v: &SlocumVehicle, jac: bool) -> Result<(DVector<f64>, DMatrix<f64>, Flown), FlightError> {
        let flown = self.fly(v, jac)?;
        let rows: usize = self.rows.iter().map(|(_, r)| r.len()).sum();
        let p = self.config.estimate.len();
        let mut r = DVector::zeros(rows);
        let mut j = DMatrix::zeros(if jac { rows } else { 0 }, p);
        let mut k = 0;
        for (o, (output, samples)) in self.rows.iter().enumerate() {
            let sigma = self.sigma[o];
            for &(i, observed) in samples {
                let Some((value, grad)) = Self::model(&flown, *output, i) else {
                    return Err(FlightError::Integration {
                        time_s: self.logged.time_s[i],
                        reason: "a fitted sample's stretch has no trim at its start".into(),
                    });
                };
                r[k] = (observed - value) / sigma;
                if jac {
                    for c in 0..p {
                        j[(k, c)] = grad[c] / sigma;
                    }
                }
                k += 1;
            }
        }
        Ok((r, j, flown))
    }
}

struct Stage<'p, 'a> {
    problem: &'p Problem<'a>,
}

impl Residuals for Stage<'_, '_> {
    type Eval = DVector<f64>;
    type Error = FlightError;

    fn system(&mut self, x: &[f64], _: &Self::Eval) -> Result<(DMatrix<f64>, DVector<f64>), FlightError> {
        let v = self.problem.vehicle_at(x).expect("an accepted point is in range");
        let (r, j, _) = self.problem.residuals(&v, true)?;
        Ok((j, r))
    }

    fn evaluate(&mut self, x: &[f64]) -> Option<Self::Eval> {
        let v = self.problem.vehicle_at(x)?;
        self.problem.residuals(&v, false).ok().map(|(r, _, _)| r)
    }

    fn cost(&self, r: &Self::Eval) -> f64 {
        r.norm_squared()
    }

    fn accepted(&mut self, trial: &Trial<'_>, eval: Self::Eval) -> Result<(Self::Eval, bool), FlightError> {
        let small = trial.step.iter().zip(trial.x).all(|(d, v)| d.abs() <= 1e-9 * (v.abs() + 1e-9));
        Ok((eval, small || trial.cost - trial.trial_cost <= 1e-12 * trial.trial_cost))
    }

    fn converged_on_rejection(&self, trial: &Trial<'_>) -> bool {
        trial.step.iter().zip(trial.x).all(|(d, v)| d.abs() <= 1e-9 * (v.abs() + 1e-9))
    }

    fn step_error(&self, e: LsqError) -> FlightError {
        identifiability(e, self.problem.config.estimate.len())
    }
}

/// Identifies the parameters `config.estimate` of `vehicle` on `log` (which must have the
/// battery column; `source` names it in messages).
pub fn identify_rigid<S: LeastSquares>(
    log: &FlightLog,
    source: &str,
    vehicle: &SlocumVehicle,
    config: &RigidConfig,
    solver: &S,
) -> Result<RigidFit, FlightError> {
    check_config(config)?;
    let logged = Logged::from_log(log, source, config.rho0)?;
    logged.check_within(vehicle, source)?;
    let (lo, hi) = config.window;
    let fitted: Vec<bool> = logged.pressure_dbar.iter().map(|d| (lo..=hi).contains(d)).collect();
    let plan = Plan::new(&logged, config.surface_m, &fitted);
    let mut in_stretch = vec![false; logged.time_s.len()];
    for r in &plan.stretches {
        in_stretch[r.clone()].fill(true);
    }
    let mut rows = Vec::new();
    for &o in &config.outputs {
        let samples: Rows = (0..logged.time_s.len())
            .filter(|&i| fitted[i] && in_stretch[i])
            .filter_map(|i| match o {
                Output::Pitch => Some((i, log.pitch_rad[i])),
                Output::Depth => Some((i, logged.depth_m[i])),
                Output::Speed => log.u_adcp_m_s.as_ref().and_then(|u| u[i]).map(|u| (i, u)),
                Output::W => {
                    let (a, b) = (i.saturating_sub(1), (i + 1).min(logged.time_s.len() - 1));
                    let dt = logged.time_s[b] - logged.time_s[a];
                    (dt > 0.0).then(|| (i, -(logged.depth_m[b] - logged.depth_m[a]) / dt))
                }
            })
            .collect();
        if o == Output::Speed && log.u_adcp_m_s.is_none() {
            return Err(FlightError::Log(crate::LogError::MissingColumn {
                source_name: source.into(),
                column: "u_adcp_m_s (the speed output is the ADCP's speed through water: join one with --adcp, or adcp= in Python)".into(),
            }));
        }
        rows.push((o, samples));
    }
    let needed = config.estimate.len() + 1;
    let count = rows.first().map_or(0, |(_, r)| r.len());
    if count < needed {
        return Err(FlightError::EmptyWindow { min: lo, max: hi, samples: count, needed });
    }
    let sigma: Vec<f64> = match &config.noise {
        Some(s) => s.clone(),
        None => config.outputs.iter().map(|o| o.default_noise()).collect(),
    };
    let mut problem = Problem { vehicle: *vehicle, config, logged: &logged, plan: &plan, rows, sigma };
    let names: Vec<&str> = config.estimate.iter().map(|q| q.name()).collect();
    let initial: Vec<f64> = config.estimate.iter().map(|&q| vehicle.get(q)).collect();
    let mut x = initial.clone();
    let (mut iterations, mut rounds) = (0, 0);
    loop {
        rounds += 1;
        let v0 = problem.vehicle_at(&x).ok_or(FlightError::InvalidValue {
            name: "starting parameters",
            value: f64::NAN,
            range: "inside each parameter's range",
        })?;
        let (r0, _, _) = problem.residuals(&v0, false)?;
        let settings = LmSettings { budget: Budget::Trials(config.max_iterations), column_floor: Some(1e-300) };
        let out = levenberg_marquardt(&mut Stage { problem: &problem }, solver, &names, x, r0, &settings)?;
        iterations += out.trials;
        if !out.converged() {
            return Err(FlightError::NoConvergence { iterations, cost: out.cost });
        }
        x = out.x;
        if config.noise.is_some() || rounds >= 20 {
            break;
        }
        // Re-estimate the noise from the raw residuals.
        let v = problem.vehicle_at(&x).expect("in range");
        let (r, _, _) = problem.residuals(&v, false)?;
        let mut k = 0;
        let mut change: f64 = 0.0;
        let mut next = problem.sigma.clone();
        for (o, (_, samples)) in problem.rows.iter().enumerate() {
            let ss: f64 = (0..samples.len()).map(|s| (r[k + s] * problem.sigma[o]).powi(2)).sum();
            k += samples.len();
            next[o] = (ss / samples.len().max(1) as f64).sqrt().max(1e-12);
            change = change.max((next[o] / problem.sigma[o] - 1.0).abs());
        }
        problem.sigma = next;
        if change < 1e-3 {
            break;
        }
    }
    finish(&problem, x, initial, iterations, rounds)
}

fn check_config(c: &RigidConfig) -> Result<(), FlightError> {
    let (lo, hi) = c.window;
    if !(lo.is_finite() && hi.is_finite() && lo < hi) {
        return Err(FlightError::BadWindow { min: lo, max: hi });
    }
    if c.estimate.is_empty() {
        return Err(FlightError::NothingToFit);
    }
    for (k, q) in c.estimate.iter().enumerate() {
        if c.estimate[..k].contains(q) {
            return Err(FlightError::Repeated { name: q.name() });
        }
    }
    for (k, o) in c.outputs.iter().enumerate() {
        if c.outputs[..k].contains(o) {
            return Err(FlightError::RepeatedOutput { name: o.name() });
        }
    }
    if c.outputs.is_empty() {
        return Err(FlightError::InvalidValue {
            name: "outputs",
            value: 0.0,
            range: "at least one of pitch, depth, speed",
        });
    }
    if let Some(s) = &c.noise {
        if s.len() != c.outputs.len() {
            return Err(FlightError::InvalidValue {
                name: "noise values",
                value: s.len() as f64,
                range: "one per output",
            });
        }
        if let Some(&bad) = s.iter().find(|v| !(v.is_finite() && **v > 0.0)) {
            return Err(FlightError::InvalidValue { name: "noise", value: bad, range: "> 0" });
        }
    }
    if !(c.rho0.is_finite() && c.rho0 > 0.0) {
        return Err(FlightError::InvalidValue { name: "rho0", value: c.rho0, range: "> 0 kg/m^3" });
    }
    if !(c.surface_m.is_finite() && c.surface_m >= 0.0) {
        return Err(FlightError::InvalidValue { name: "surface_depth", value: c.surface_m, range: ">= 0 m" });
    }
    Ok(())
}

/// Standard errors, correlations and misfits at the estimate `x`.
fn finish(
    problem: &Problem<'_>,
    x: Vec<f64>,
    initial: Vec<f64>,
    iterations: usize,
    rounds: usize,
) -> Result<RigidFit, FlightError> {
    let v = problem.vehicle_at(&x).expect("in range");
    let (r, j, flown) = problem.residuals(&v, true)?;
    let p = x.len();
    let m = j.transpose() * &j;
    let m_inv = m.clone().try_inverse().ok_or_else(|| FlightError::NotIdentifiable {
        involved: problem.config.estimate.iter().map(|q| q.name().to_string()).collect(),
        fitted: p,
    })?;
    // Sample blocks: per sample, the rows of every output at it.
    let outputs = problem.rows.len();
    let mut at: std::collections::BTreeMap<usize, Vec<(usize, usize)>> = Default::default();
    let mut k = 0;
    for (o, (_, samples)) in problem.rows.iter().enumerate() {
        for &(i, _) in samples {
            at.entry(i).or_default().push((o, k));
            k += 1;
        }
    }
    // Runs of consecutive fitted samples (the depth restarts at each).
    let mut middle = DMatrix::zeros(p, p);
    let mut block_rows: Vec<DMatrix<f64>> = Vec::new();
    let mut block_res: Vec<DVector<f64>> = Vec::new();
    let mut last: Option<usize> = None;
    let flush = |rows: &mut Vec<DMatrix<f64>>, res: &mut Vec<DVector<f64>>, middle: &mut DMatrix<f64>| {
        if !rows.is_empty() {
            let l = problem.config.lags.lags(rows.len());
            *middle += colored_middle(rows, res, l);
            rows.clear();
            res.clear();
        }
    };
    for (&i, entries) in &at {
        if last.is_some_and(|l| l + 1 != i || problem.plan.resets[i]) {
            flush(&mut block_rows, &mut block_res, &mut middle);
        }
        let mut a = DMatrix::zeros(outputs, p);
        let mut e = DVector::zeros(outputs);
        for &(o, row) in entries {
            // A_i = R^-1 S_i and v_i raw: (J row / sigma) / sigma * sigma... = J_row / sigma.
            for c in 0..p {
                a[(o, c)] = j[(row, c)] / problem.sigma[o];
            }
            e[o] = r[row] * problem.sigma[o];
        }
        block_rows.push(a);
        block_res.push(e);
        last = Some(i);
    }
    flush(&mut block_rows, &mut block_res, &mut middle);
    let corrected = &m_inv * middle * &m_inv;
    let se = |c: &DMatrix<f64>, i: usize| c[(i, i)].max(0.0).sqrt();
    let estimates = (0..p)
        .map(|i| RigidEstimate {
            param: problem.config.estimate[i],
            initial: initial[i],
            value: x[i],
            std_error: se(&m_inv, i),
            std_error_corrected: se(&corrected, i),
        })
        .collect();
    let correlation = DMatrix::from_fn(p, p, |a, b| corrected[(a, b)] / (se(&corrected, a) * se(&corrected, b)));
    let mut misfit = Vec::new();
    let mut k = 0;
    for (o, (output, samples)) in problem.rows.iter().enumerate() {
        let ss: f64 = (0..samples.len()).map(|s| (r[k + s] * problem.sigma[o]).powi(2)).sum();
        k += samples.len();
        misfit.push(OutputMisfit {
            output: *output,
            samples: samples.len(),
            rms: (ss / samples.len().max(1) as f64).sqrt(),
            noise: problem.sigma[o],
        });
    }
    let mut warnings = Vec::new();
    if !flown.untrimmed.is_empty() {
        warnings.push(format!(
            "{} stretch(es) left out: the logged inputs at their start have no trim (first at t = {} s)",
            flown.untrimmed.len(),
            flown.untrimmed[0]
        ));
    }
    let scaled = DMatrix::from_fn(p, p, |a, b| m[(a, b)] / (m[(a, a)] * m[(b, b)]).sqrt());
    let eig = scaled.symmetric_eigenvalues();
    let (lo, hi) = eig.iter().fold((f64::INFINITY, 0f64), |(l, h), &e| (l.min(e), h.max(e)));
    if lo <= 0.0 || hi / lo > 1e12 {
        warnings.push(format!(
            "the information matrix is poorly conditioned (scaled condition number {:.1e}): some combination of the estimates is barely determined",
            hi / lo
        ));
    }
    Ok(RigidFit {
        vehicle: v,
        estimates,
        correlation,
        misfit,
        flown,
        plan: problem.plan.clone(),
        window: problem.config.window,
        rho0: problem.config.rho0,
        iterations,
        rounds,
        warnings,
    })
}
