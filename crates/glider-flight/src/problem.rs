//! The least-squares problem of a calibration, as a [`Residuals`] problem of the generic
//! Levenberg-Marquardt loop, for any [`FlightModel`].
//!
//! The unknowns are the shared fitted constants followed, in a per-segment calibration, by one
//! value of the per-segment constant for every segment: x = [q_1 .. q_n, v_1 .. v_S]. Sample i of
//! segment s(i) sees the shared constants and v_s(i); its residual row has the derivatives with
//! respect to the shared constants in the first n columns and the one with respect to its own
//! segment's constant in column n + s(i) (for a dynamic model also those of the earlier
//! segments whose values still move it, in their columns). Marquardt's method (Nocedal & Wright, *Numerical
//! Optimization*, 2nd ed., section 10.3): the step solves [J; sqrt(lambda) D] d = [-r; 0],
//! D = diag of the column norms of J (at least 1e-300), with the damping schedule of output
//! error (lambda from 1e-3 tenfold up to 1e12 on rejected steps, then no convergence; tenfold
//! down to 1e-6 and then none on accepted ones). A trial is accepted when the cost does not
//! rise; the fit has converged when every component of the step is below 1e-10 of its value
//! (accepted or not) or an accepted step lowers the cost by at most 1e-15 of it. Every trial,
//! accepted or rejected, counts against the iteration limit.
use super::FlightError;
use crate::flight_model::{FlightModel, Series};
use lsq_solver::{Budget, LeastSquares, LmSettings, LsqError, Residuals, Trial, levenberg_marquardt};
use nalgebra::{DMatrix, DVector};

/// The log, the fitted samples and what the residuals need of them.
pub(super) struct Problem<'a, M: FlightModel> {
    /// The flight model.
    pub model: M,
    /// Times of every log sample (s).
    pub time_s: &'a [f64],
    /// Inputs of every log sample.
    pub inputs: Vec<M::Input>,
    /// The fitted samples (indices into `inputs`, increasing).
    pub window: Vec<usize>,
    /// dh/dt of the fitted samples (m/s).
    pub w_obs: Vec<f64>,
    /// The set of constants of every log sample: its segment, or, for samples outside every
    /// segment, the set after the segments' (the shared constants with the per-segment
    /// constant at its starting value). All 0 without segments.
    pub set_of: Vec<usize>,
    /// Segment of each fitted sample (all 0 without segments).
    pub segment: Vec<usize>,
    /// The per-segment constant and the number of segments.
    pub per: Option<(M::Param, usize)>,
    /// (index into the fitted samples, ADCP speed (m/s)).
    pub adcp: Vec<(usize, f64)>,
    /// Weight of the ADCP rows.
    pub adcp_weight: f64,
    /// The shared fitted constants.
    pub fit: &'a [M::Param],
    /// Fixed values (and starting values) of the constants.
    pub initial: M::Params,
}

impl<M: FlightModel> Problem<'_, M> {
    /// Number of unknowns.
    pub fn unknowns(&self) -> usize {
        self.fit.len() + self.per.as_ref().map_or(0, |(_, s)| *s)
    }

    /// The constants of every segment at `x`, then the set of the samples outside every
    /// segment (one set without segments).
    pub fn params_at(&self, x: &[f64]) -> Result<Vec<M::Params>, FlightError> {
        let n = self.fit.len();
        let mut base = self.initial;
        for (q, &v) in self.fit.iter().zip(x) {
            self.model.set(&mut base, *q, v)?;
        }
        match self.per {
            None => Ok(vec![base]),
            Some((q, s)) => {
                let mut sets = (0..s)
                    .map(|k| {
                        let mut p = base;
                        self.model.set(&mut p, q, x[n + k])?;
                        Ok(p)
                    })
                    .collect::<Result<Vec<_>, FlightError>>()?;
                sets.push(base);
                Ok(sets)
            }
        }
    }

    /// The model's flight at the fitted samples with the sets `ps`, with derivatives if asked.
    pub fn flights(
        &self,
        ps: &[M::Params],
        jac: bool,
        continuation: bool,
    ) -> Result<Vec<crate::SampleFlight>, FlightError> {
        let series = Series { time_s: self.time_s, inputs: &self.inputs, sets: ps, set_of: &self.set_of };
        let (wrt, per): (&[M::Param], _) = if jac { (self.fit, self.per) } else { (&[], None) };
        self.model.flights(&series, &self.window, wrt, per, continuation)
    }

    /// Residuals and, if asked, their Jacobian.
    pub fn residuals(
        &self,
        ps: &[M::Params],
        jac: bool,
        continuation: bool,
    ) -> Result<(DVector<f64>, DMatrix<f64>), FlightError> {
        let (m, n) = (self.window.len(), self.fit.len());
        let cols = self.unknowns();
        let rows = m + self.adcp.len();
        let mut r = DVector::zeros(rows);
        let mut j = DMatrix::zeros(if jac { rows } else { 0 }, cols);
        let sw = self.adcp_weight.sqrt();
        let mut adcp = self.adcp.iter().enumerate().peekable();
        let series = Series { time_s: self.time_s, inputs: &self.inputs, sets: ps, set_of: &self.set_of };
        let (wrt, per): (&[M::Param], _) = if jac { (self.fit, self.per) } else { (&[], None) };
        self.model.fly(&series, &self.window, wrt, per, continuation, |i, f| {
            r[i] = f.flight.w - self.w_obs[i];
            let adcp_row = adcp.next_if(|(_, (k, _))| *k == i).map(|(row, (_, u))| (m + row, *u));
            if let Some((row, u)) = adcp_row {
                r[row] = sw * (f.flight.speed - u);
            }
            if jac {
                for (k, (dw, du)) in f.dw.iter().zip(&f.du).enumerate() {
                    j[(i, k)] = *dw;
                    if let Some((row, _)) = adcp_row {
                        j[(row, k)] = sw * du;
                    }
                }
                for &(set, dw, du) in &f.per_set {
                    j[(i, n + set)] = dw;
                    if let Some((row, _)) = adcp_row {
                        j[(row, n + set)] = sw * du;
                    }
                }
            }
        })?;
        Ok((r, j))
    }
}

/// The calibration on the continued or the physical model, as the loop sees it.
struct Stage<'p, 'a, M: FlightModel> {
    problem: &'p Problem<'a, M>,
    continuation: bool,
    fitted: usize,
}

impl<M: FlightModel> Stage<'_, '_, M> {
    /// Whether every component of the step is below 1e-10 of its value.
    fn small(trial: &Trial<'_>) -> bool {
        trial.step.iter().zip(trial.x).all(|(d, v)| d.abs() <= 1e-10 * (v.abs() + 1e-12))
    }
}

impl<M: FlightModel> Residuals for Stage<'_, '_, M> {
    /// The constants at the point and its residuals.
    type Eval = (Vec<M::Params>, DVector<f64>);
    type Error = FlightError;

    fn system(&mut self, _: &[f64], (ps, _): &Self::Eval) -> Result<(DMatrix<f64>, DVector<f64>), FlightError> {
        let (r, j) = self.problem.residuals(ps, true, self.continuation)?;
        Ok((j, -r))
    }

    fn evaluate(&mut self, x: &[f64]) -> Option<Self::Eval> {
        let ps = self.problem.params_at(x).ok()?;
        let (r, _) = self.problem.residuals(&ps, false, self.continuation).ok()?;
        Some((ps, r))
    }

    fn cost(&self, (_, r): &Self::Eval) -> f64 {
        r.norm_squared()
    }

    fn accepted(&mut self, trial: &Trial<'_>, eval: Self::Eval) -> Result<(Self::Eval, bool), FlightError> {
        let reduction = trial.cost - trial.trial_cost;
        Ok((eval, Self::small(trial) || reduction <= 1e-15 * trial.trial_cost))
    }

    fn converged_on_rejection(&self, trial: &Trial<'_>) -> bool {
        Self::small(trial)
    }

    fn step_error(&self, e: LsqError) -> FlightError {
        identifiability(e, self.fitted)
    }
}

/// Levenberg-Marquardt from `x` with at most `max_iterations` trials: returns the minimiser
/// and the number of trials.
pub(super) fn levenberg_marquardt_fit<M: FlightModel, S: LeastSquares>(
    problem: &Problem<'_, M>,
    solver: &S,
    names: &[&str],
    x: Vec<f64>,
    continuation: bool,
    max_iterations: usize,
) -> Result<(Vec<f64>, usize), FlightError> {
    let ps = problem.params_at(&x)?;
    let (r, _) = problem.residuals(&ps, false, continuation)?;
    let mut stage = Stage { problem, continuation, fitted: names.len() };
    let settings = LmSettings { budget: Budget::Trials(max_iterations), column_floor: Some(1e-300) };
    let out = levenberg_marquardt(&mut stage, solver, names, x, (ps, r), &settings)?;
    if out.converged() {
        Ok((out.x, out.trials))
    } else {
        Err(FlightError::NoConvergence { iterations: out.trials, cost: out.cost })
    }
}

/// A rank-deficient step names the parameters; anything else is a least-squares failure.
pub(super) fn identifiability(e: LsqError, fitted: usize) -> FlightError {
    match e {
        LsqError::RankDeficient { involved, .. } => FlightError::NotIdentifiable { involved, fitted },
        other => FlightError::Lsq(Box::new(other)),
    }
}
