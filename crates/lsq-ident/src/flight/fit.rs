//! Calibration of the steady-state flight model: Levenberg-Marquardt on the vertical-speed
//! residuals (plus, optionally, weighted speed-through-water residuals), every step a linear
//! least-squares problem solved through the [`LeastSquares`] trait, with the exact Jacobian of
//! [`flight_with_gradient`]. Standard errors are s^2 (J^T J)^-1 at the optimum.
//!
//! The cost is gliderflight's: sum over the samples in the depth window of (w - dh/dt)^2, with
//! w = 0 where the model has no steady flight (those residuals do not depend on the
//! parameters), plus `weight` times sum (U - U_adcp)^2 over the window samples with an ADCP
//! speed. Marquardt's method (Nocedal & Wright, *Numerical Optimization*, 2nd ed., section
//! 10.3): the step solves [J; sqrt(lambda) D] d = [-r; 0], D = diag of the column norms of J.
use super::FlightError;
use super::log::FlightLog;
use super::model::{FlightInput, FlightParam, FlightParams, flight_with_gradient_ext, steady_flight};
use crate::{LeastSquares, LsqError};
use nalgebra::{DMatrix, DVector};

/// A pair whose correlation exceeds this in magnitude is reported as not separately identifiable.
pub const CORRELATION_LIMIT: f64 = 0.999;

/// The settings of a calibration.
#[derive(Debug, Clone, PartialEq)]
pub struct FitConfig {
    /// Parameters to fit (a subset of [`FlightParam::FITTABLE`], no repeats).
    pub fit: Vec<FlightParam>,
    /// Fixed values and starting values of the fitted ones.
    pub initial: FlightParams,
    /// Depth window [m] (pressure in dbar taken as metres), inclusive at both ends. Samples
    /// whose dh/dt is undefined (repeated time stamps on both sides) are left out as well.
    pub min_depth: f64,
    /// Upper end of the depth window [m].
    pub max_depth: f64,
    /// Density converting pressure into depth for dh/dt [kg/m^3] (gliderflight's rho0).
    pub rho0: f64,
    /// Weight of the speed-through-water residuals against the vertical-speed ones (`None`:
    /// vertical speed only).
    pub adcp_weight: Option<f64>,
    /// Iteration limit of Levenberg-Marquardt.
    pub max_iterations: usize,
}

impl FitConfig {
    /// The settings of the published comet fit: C_d0 and m_g, a_h = 3.8, C_d1 = 10.5, 10-35 m,
    /// rho0 = 1004, from C_d0 = 0.15, m_g = 70 kg, V_g = 70/1004 m^3.
    pub fn comet_reference() -> Self {
        let initial = FlightParams { cd1: Some(10.5), ..FlightParams::default() };
        Self {
            fit: vec![FlightParam::Cd0, FlightParam::Mg],
            initial,
            min_depth: 10.0,
            max_depth: 35.0,
            rho0: 1004.0,
            adcp_weight: None,
            max_iterations: 100,
        }
    }
}

/// Modelled against ADCP speed through water over the window samples that have one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AdcpComparison {
    /// rms of U_model - U_adcp [m/s].
    pub rms: f64,
    /// Mean of U_model - U_adcp [m/s].
    pub bias: f64,
    /// Samples compared.
    pub samples: usize,
}

/// The result of a calibration.
#[derive(Debug, Clone, PartialEq)]
pub struct FlightFit {
    /// All constants at the optimum (fitted and fixed).
    pub params: FlightParams,
    /// The fitted parameters, in the order of the configuration.
    pub names: Vec<FlightParam>,
    /// Their values.
    pub values: Vec<f64>,
    /// Standard errors sqrt(s^2 diag (J^T J)^-1), s^2 = |r|^2 / (m - n). They treat the
    /// residuals as independent, which 1-Hz flight data are not: read them as lower bounds.
    pub std_error: Vec<f64>,
    /// Correlation matrix of the estimates.
    pub correlation: DMatrix<f64>,
    /// rms of w - dh/dt over the window [m/s].
    pub rms_vertical_speed: f64,
    /// Samples in the depth window.
    pub samples_used: usize,
    /// Window samples where the model has no steady flight at the optimum (U = w = 0).
    pub samples_without_flight: usize,
    /// Modelled against ADCP speed (window samples with an ADCP value), if the log has them.
    pub adcp: Option<AdcpComparison>,
    /// Pairs that cannot be separately identified (|correlation| > [`CORRELATION_LIMIT`]).
    pub unidentifiable_pairs: Vec<(FlightParam, FlightParam, f64)>,
    /// Levenberg-Marquardt iterations (accepted and rejected steps).
    pub iterations: usize,
}

impl FlightFit {
    /// One sentence per pair that cannot be separately identified.
    pub fn identifiability_notes(&self) -> Vec<String> {
        self.unidentifiable_pairs
            .iter()
            .map(|(a, b, r)| {
                let why = if matches!((a, b), (FlightParam::Mg, FlightParam::Vg) | (FlightParam::Vg, FlightParam::Mg)) {
                    ": they enter only through rho V_g - m_g, so they trade off unless the density varies \
                     strongly or another constraint fixes one"
                } else {
                    ""
                };
                format!("{a} and {b} cannot be separately identified (correlation {r:.6}){why}")
            })
            .collect()
    }
}

/// The window samples and what the residuals need of them.
struct Problem<'a> {
    inputs: Vec<FlightInput>,
    w_obs: Vec<f64>,
    adcp: Vec<(usize, f64)>,
    adcp_weight: f64,
    config: &'a FitConfig,
}

impl Problem<'_> {
    fn params_at(&self, x: &[f64]) -> Result<FlightParams, FlightError> {
        let mut p = self.config.initial;
        for (q, &v) in self.config.fit.iter().zip(x) {
            p.set(*q, v)?;
        }
        Ok(p)
    }

    /// Residuals and, if asked, their Jacobian.
    fn residuals(&self, p: &FlightParams, jac: bool, continuation: bool) -> (DVector<f64>, DMatrix<f64>) {
        let (m, n) = (self.inputs.len(), self.config.fit.len());
        let rows = m + self.adcp.len();
        let mut r = DVector::zeros(rows);
        let mut j = DMatrix::zeros(if jac { rows } else { 0 }, n);
        let wrt: &[FlightParam] = if jac { &self.config.fit } else { &[] };
        let mut speeds = vec![0.0; m];
        let mut du_all = if jac { DMatrix::zeros(m, n) } else { DMatrix::zeros(0, n) };
        for (i, x) in self.inputs.iter().enumerate() {
            let (f, dw, du) = flight_with_gradient_ext(p, x, wrt, continuation);
            r[i] = f.w - self.w_obs[i];
            speeds[i] = f.speed;
            for k in 0..wrt.len() {
                j[(i, k)] = dw[k];
                du_all[(i, k)] = du[k];
            }
        }
        let sw = self.adcp_weight.sqrt();
        for (row, &(i, u)) in self.adcp.iter().enumerate() {
            r[m + row] = sw * (speeds[i] - u);
            for k in 0..wrt.len() {
                j[(m + row, k)] = sw * du_all[(i, k)];
            }
        }
        (r, j)
    }
}

/// Calibrates the flight model on `log` with `solver` for every linear step.
pub fn calibrate<S: LeastSquares>(log: &FlightLog, config: &FitConfig, solver: &S) -> Result<FlightFit, FlightError> {
    check_config(config)?;
    let w_all = log.observed_vertical_speed(config.rho0);
    let window: Vec<usize> = (0..log.len())
        .filter(|&i| w_all[i].is_finite() && (config.min_depth..=config.max_depth).contains(&log.depth_m(i)))
        .collect();
    let n = config.fit.len();
    if window.len() <= n {
        return Err(FlightError::EmptyWindow {
            min: config.min_depth,
            max: config.max_depth,
            samples: window.len(),
            needed: n + 1,
        });
    }
    let adcp_weight = config.adcp_weight.unwrap_or(0.0);
    let adcp: Vec<(usize, f64)> = match (&log.u_adcp_m_s, config.adcp_weight) {
        (Some(u), Some(_)) => window.iter().enumerate().filter_map(|(k, &i)| u[i].map(|v| (k, v))).collect(),
        (None, Some(_)) => return Err(FlightError::NoAdcp),
        _ => Vec::new(),
    };
    let problem = Problem {
        inputs: window.iter().map(|&i| log.input(i)).collect(),
        w_obs: window.iter().map(|&i| w_all[i]).collect(),
        adcp,
        adcp_weight,
        config,
    };
    let names: Vec<&str> = config.fit.iter().map(|q| q.name()).collect();
    let x0: Vec<f64> = config.fit.iter().map(|q| config.initial.get(*q)).collect();
    // Approach on the continued model (stalled samples keep a gradient), finish on the physical
    // one (gliderflight's cost: U = w = 0 where there is no steady flight).
    let (x1, it1) = levenberg_marquardt(&problem, solver, &names, x0, true)?;
    let (x, it2) = levenberg_marquardt(&problem, solver, &names, x1, false)?;
    let iterations = it1 + it2;
    let p = problem.params_at(&x)?;
    let (r, j) = problem.residuals(&p, true, false);
    let cost = r.norm_squared();
    // Covariance from the Jacobian at the optimum (this solve also performs the rank test).
    let final_step = solver.solve(&j, &(-&r), &names).map_err(|e| identifiability(e, config))?;
    let m = r.len();
    let s2 = cost / (m - n) as f64;
    let cov = &final_step.cov_unscaled * s2;
    let std_error: Vec<f64> = (0..n).map(|k| cov[(k, k)].sqrt()).collect();
    let correlation = DMatrix::from_fn(n, n, |a, b| cov[(a, b)] / (std_error[a] * std_error[b]));
    let mut unidentifiable_pairs = Vec::new();
    for a in 0..n {
        for b in a + 1..n {
            if correlation[(a, b)].abs() > CORRELATION_LIMIT {
                unidentifiable_pairs.push((config.fit[a], config.fit[b], correlation[(a, b)]));
            }
        }
    }
    let w_sq: f64 = r.rows(0, problem.inputs.len()).norm_squared();
    let samples_without_flight = problem.inputs.iter().filter(|x| !steady_flight(&p, x).flies).count();
    let adcp = compare_adcp(log, &p, &window);
    Ok(FlightFit {
        params: p,
        names: config.fit.clone(),
        values: x,
        std_error,
        correlation,
        rms_vertical_speed: (w_sq / problem.inputs.len() as f64).sqrt(),
        samples_used: window.len(),
        samples_without_flight,
        adcp,
        unidentifiable_pairs,
        iterations,
    })
}

/// Levenberg-Marquardt from `x`: returns the minimiser and the number of iterations.
fn levenberg_marquardt<S: LeastSquares>(
    problem: &Problem<'_>,
    solver: &S,
    names: &[&str],
    mut x: Vec<f64>,
    continuation: bool,
) -> Result<(Vec<f64>, usize), FlightError> {
    let config = problem.config;
    let mut p = problem.params_at(&x)?;
    let (mut r, mut j) = problem.residuals(&p, true, continuation);
    let mut cost = r.norm_squared();
    let mut lambda = 0.0_f64;
    let mut iterations = 0;
    while iterations < config.max_iterations {
        iterations += 1;
        let step = lm_step(solver, &j, &r, lambda, names).map_err(|e| identifiability(e, config))?;
        let small = step.iter().zip(&x).all(|(d, v)| d.abs() <= 1e-10 * (v.abs() + 1e-12));
        let trial: Vec<f64> = x.iter().zip(step.iter()).map(|(v, d)| v + d).collect();
        let accepted = match problem.params_at(&trial) {
            Ok(pt) => {
                let (rt, _) = problem.residuals(&pt, false, continuation);
                let ct = rt.norm_squared();
                (ct <= cost).then_some((pt, ct))
            }
            Err(_) => None,
        };
        match accepted {
            Some((pt, ct)) => {
                let reduction = cost - ct;
                (x, p, cost) = (trial, pt, ct);
                (r, j) = problem.residuals(&p, true, continuation);
                lambda = if lambda < 1e-6 { 0.0 } else { lambda / 10.0 };
                if small || reduction <= 1e-15 * cost {
                    return Ok((x, iterations));
                }
            }
            None if small => return Ok((x, iterations)),
            None => lambda = if lambda == 0.0 { 1e-3 } else { lambda * 10.0 },
        }
        if lambda > 1e12 {
            break;
        }
    }
    Err(FlightError::NoConvergence { iterations, cost })
}

/// One Levenberg-Marquardt step: Gauss-Newton for lambda = 0, else the augmented system.
fn lm_step<S: LeastSquares>(
    solver: &S,
    j: &DMatrix<f64>,
    r: &DVector<f64>,
    lambda: f64,
    names: &[&str],
) -> Result<DVector<f64>, LsqError> {
    let (m, n) = j.shape();
    let sol = if lambda == 0.0 {
        solver.solve(j, &(-r), names)
    } else {
        let mut a = DMatrix::zeros(m + n, n);
        a.rows_mut(0, m).copy_from(j);
        let mut b = DVector::zeros(m + n);
        b.rows_mut(0, m).copy_from(&(-r));
        for k in 0..n {
            a[(m + k, k)] = lambda.sqrt() * j.column(k).norm().max(1e-300);
        }
        solver.solve(&a, &b, names)
    };
    Ok(sol?.x)
}

fn identifiability(e: LsqError, config: &FitConfig) -> FlightError {
    match e {
        LsqError::RankDeficient { involved, .. } => FlightError::NotIdentifiable { involved, fitted: config.fit.len() },
        other => FlightError::Lsq(Box::new(other)),
    }
}

fn check_config(config: &FitConfig) -> Result<(), FlightError> {
    if config.fit.is_empty() {
        return Err(FlightError::NothingToFit);
    }
    for (k, q) in config.fit.iter().enumerate() {
        if !q.is_fittable() {
            return Err(FlightError::NotFittable { name: q.name() });
        }
        if config.fit[..k].contains(q) {
            return Err(FlightError::Repeated { name: q.name() });
        }
    }
    let window_ok = config.min_depth.is_finite() && config.max_depth.is_finite() && config.min_depth < config.max_depth;
    if !window_ok {
        return Err(FlightError::BadWindow { min: config.min_depth, max: config.max_depth });
    }
    if !(config.rho0.is_finite() && config.rho0 > 0.0) {
        return Err(FlightError::InvalidValue { name: "rho0", value: config.rho0, range: "> 0 kg/m^3" });
    }
    if let Some(w) = config.adcp_weight
        && !(w.is_finite() && w > 0.0)
    {
        return Err(FlightError::InvalidValue { name: "adcp_weight", value: w, range: "> 0" });
    }
    Ok(())
}

/// Modelled minus ADCP speed over the `samples` that have an ADCP value (`None` without any).
pub fn compare_adcp(log: &FlightLog, p: &FlightParams, samples: &[usize]) -> Option<AdcpComparison> {
    let u = log.u_adcp_m_s.as_ref()?;
    let diffs: Vec<f64> =
        samples.iter().filter_map(|&i| u[i].map(|v| steady_flight(p, &log.input(i)).speed - v)).collect();
    if diffs.is_empty() {
        return None;
    }
    let k = diffs.len() as f64;
    Some(AdcpComparison {
        rms: (diffs.iter().map(|d| d * d).sum::<f64>() / k).sqrt(),
        bias: diffs.iter().sum::<f64>() / k,
        samples: diffs.len(),
    })
}

/// The model along the whole log: time, observed and modelled vertical speed, modelled speed
/// through water and whether each sample is in the depth window (for figures).
#[derive(Debug, Clone, PartialEq)]
pub struct FlightTrace {
    /// Time [s].
    pub time_s: Vec<f64>,
    /// dh/dt from pressure [m/s].
    pub w_observed: Vec<f64>,
    /// Modelled w [m/s].
    pub w_model: Vec<f64>,
    /// Modelled speed through water U [m/s].
    pub speed: Vec<f64>,
    /// Inside the depth window.
    pub in_window: Vec<bool>,
}

/// Evaluates the model with `p` on every sample of `log`.
pub fn trace(log: &FlightLog, p: &FlightParams, config: &FitConfig) -> FlightTrace {
    let flights: Vec<_> = (0..log.len()).map(|i| steady_flight(p, &log.input(i))).collect();
    FlightTrace {
        time_s: log.time_s.clone(),
        w_observed: log.observed_vertical_speed(config.rho0),
        w_model: flights.iter().map(|f| f.w).collect(),
        speed: flights.iter().map(|f| f.speed).collect(),
        in_window: (0..log.len()).map(|i| (config.min_depth..=config.max_depth).contains(&log.depth_m(i))).collect(),
    }
}
