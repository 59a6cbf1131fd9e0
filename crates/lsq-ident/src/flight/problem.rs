//! The least-squares problem of a calibration and its Levenberg-Marquardt solution.
//!
//! The unknowns are the shared fitted constants followed, in a per-segment calibration, by one
//! value of the per-segment constant for every segment: x = [q_1 .. q_n, v_1 .. v_S]. Sample i of
//! segment s(i) sees the shared constants and v_s(i); its residual row has the derivatives with
//! respect to the shared constants in the first n columns and the one with respect to its own
//! segment's constant in column n + s(i). Marquardt's method (Nocedal & Wright, *Numerical
//! Optimization*, 2nd ed., section 10.3): the step solves [J; sqrt(lambda) D] d = [-r; 0],
//! D = diag of the column norms of J, with the damping schedule of output error (lambda from
//! 1e-3 tenfold up to 1e12 on rejected steps, then no convergence; tenfold down to 1e-6 and
//! then none on accepted ones).
use super::FlightError;
use super::fit::FitConfig;
use super::model::{FlightInput, FlightParam, FlightParams, flight_with_gradient_ext};
use crate::{LeastSquares, LsqError};
use nalgebra::{DMatrix, DVector};

/// The window samples and what the residuals need of them.
pub(super) struct Problem<'a> {
    /// Inputs of the fitted samples.
    pub inputs: Vec<FlightInput>,
    /// dh/dt of the fitted samples (m/s).
    pub w_obs: Vec<f64>,
    /// Segment of each fitted sample (all 0 without segments).
    pub segment: Vec<usize>,
    /// The per-segment constant and the number of segments.
    pub per: Option<(FlightParam, usize)>,
    /// (index into `inputs`, ADCP speed (m/s)).
    pub adcp: Vec<(usize, f64)>,
    /// Weight of the ADCP rows.
    pub adcp_weight: f64,
    /// The settings.
    pub config: &'a FitConfig,
}

impl Problem<'_> {
    /// Number of unknowns.
    pub fn unknowns(&self) -> usize {
        self.config.fit.len() + self.per.map_or(0, |(_, s)| s)
    }

    /// The constants of every segment at `x` (one set without segments).
    pub fn params_at(&self, x: &[f64]) -> Result<Vec<FlightParams>, FlightError> {
        let n = self.config.fit.len();
        let mut base = self.config.initial;
        for (q, &v) in self.config.fit.iter().zip(x) {
            base.set(*q, v)?;
        }
        match self.per {
            None => Ok(vec![base]),
            Some((q, s)) => (0..s)
                .map(|k| {
                    let mut p = base;
                    p.set(q, x[n + k])?;
                    Ok(p)
                })
                .collect(),
        }
    }

    /// Residuals and, if asked, their Jacobian.
    pub fn residuals(&self, ps: &[FlightParams], jac: bool, continuation: bool) -> (DVector<f64>, DMatrix<f64>) {
        let (m, n) = (self.inputs.len(), self.config.fit.len());
        let cols = self.unknowns();
        let rows = m + self.adcp.len();
        let mut r = DVector::zeros(rows);
        let mut j = DMatrix::zeros(if jac { rows } else { 0 }, cols);
        let mut wrt: Vec<FlightParam> = if jac { self.config.fit.clone() } else { Vec::new() };
        if let (true, Some((q, _))) = (jac, self.per) {
            wrt.push(q);
        }
        let mut speeds = vec![0.0; m];
        let mut du_all = DMatrix::zeros(if jac { m } else { 0 }, cols);
        for (i, x) in self.inputs.iter().enumerate() {
            let s = self.segment[i];
            let (f, dw, du) = flight_with_gradient_ext(&ps[s], x, &wrt, continuation);
            r[i] = f.w - self.w_obs[i];
            speeds[i] = f.speed;
            if jac {
                for k in 0..n {
                    j[(i, k)] = dw[k];
                    du_all[(i, k)] = du[k];
                }
                if self.per.is_some() {
                    j[(i, n + s)] = dw[n];
                    du_all[(i, n + s)] = du[n];
                }
            }
        }
        let sw = self.adcp_weight.sqrt();
        for (row, &(i, u)) in self.adcp.iter().enumerate() {
            r[m + row] = sw * (speeds[i] - u);
            if jac {
                for k in 0..cols {
                    j[(m + row, k)] = sw * du_all[(i, k)];
                }
            }
        }
        (r, j)
    }
}

/// Levenberg-Marquardt from `x`: returns the minimiser and the number of iterations.
pub(super) fn levenberg_marquardt<S: LeastSquares>(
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
    let mut damping = crate::solver::Damping::default();
    let mut iterations = 0;
    while iterations < config.max_iterations {
        iterations += 1;
        let d: Vec<f64> = j.column_iter().map(|c| c.norm().max(1e-300)).collect();
        let step = crate::solver::marquardt_step(solver, &j, &(-&r), &d, damping.lambda(), names)
            .map_err(|e| identifiability(e, names.len()))?;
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
                damping.relax();
                if small || reduction <= 1e-15 * cost {
                    return Ok((x, iterations));
                }
            }
            None if small => return Ok((x, iterations)),
            None => {
                if !damping.raise() {
                    break;
                }
            }
        }
    }
    Err(FlightError::NoConvergence { iterations, cost })
}

/// A rank-deficient step names the parameters; anything else is a least-squares failure.
pub(super) fn identifiability(e: LsqError, fitted: usize) -> FlightError {
    match e {
        LsqError::RankDeficient { involved, .. } => FlightError::NotIdentifiable { involved, fitted },
        other => FlightError::Lsq(Box::new(other)),
    }
}
