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
use lsq_solver::{BlockCompression, Budget, LeastSquares, LmSettings, LsqError, Residuals, Trial, levenberg_marquardt};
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

    /// The residuals at `ps` and the linear system `(A, b)` of a step from them: `|A d - b|^2`
    /// equals `|J d + r|^2` up to a constant, so both have the same minimiser, column norms,
    /// singular values and `(A^T A)^-1`. Without segments A is the Jacobian and b = -r. With
    /// segments each segment's rows (with their ADCP rows) are replaced by their QR factor over
    /// the columns they touch ([`BlockCompression`]): a deployment's tall Jacobian (samples x
    /// (shared + dives)) and its SVD are never formed, only a few rows per dive.
    pub fn system(&self, ps: &[M::Params], continuation: bool) -> Result<(DVector<f64>, StepSystem), FlightError> {
        if self.per.is_none() {
            let (r, j) = self.residuals(ps, true, continuation)?;
            let b = -&r;
            return Ok((r, (j, b)));
        }
        let (m, n) = (self.window.len(), self.fit.len());
        let mut r = DVector::zeros(m + self.adcp.len());
        let sw = self.adcp_weight.sqrt();
        let mut adcp = self.adcp.iter().enumerate().peekable();
        let series = Series { time_s: self.time_s, inputs: &self.inputs, sets: ps, set_of: &self.set_of };
        let mut compression = BlockCompression::new(self.unknowns());
        let mut block: Vec<BlockRow> = Vec::new();
        let mut current = None;
        self.model.fly(&series, &self.window, self.fit, self.per, continuation, |i, f| {
            if current != Some(self.segment[i]) {
                flush(&mut compression, &mut block, n);
                current = Some(self.segment[i]);
            }
            r[i] = f.flight.w - self.w_obs[i];
            if let Some((row, (_, u))) = adcp.next_if(|(_, (k, _))| *k == i) {
                let row = m + row;
                r[row] = sw * (f.flight.speed - u);
                let own = f.per_set.iter().map(|&(set, _, du)| (set, sw * du)).collect();
                block.push(BlockRow { shared: f.du.iter().map(|d| sw * d).collect(), own, rhs: -r[row] });
            }
            let own = f.per_set.iter().map(|&(set, dw, _)| (set, dw)).collect();
            block.push(BlockRow { shared: f.dw, own, rhs: -r[i] });
        })?;
        flush(&mut compression, &mut block, n);
        Ok((r, compression.finish()))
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

/// The linear system `(A, b)` of a step: it minimises `|A d - b|`.
pub(super) type StepSystem = (DMatrix<f64>, DVector<f64>);

/// One row of a segment's block: the derivatives in the shared constants, those in the
/// per-segment values it depends on (set, derivative), and the right-hand side.
struct BlockRow {
    shared: Vec<f64>,
    own: Vec<(usize, f64)>,
    rhs: f64,
}

/// Compresses the rows of `block` (emptied) over the shared columns and every segment column
/// they touch.
fn flush(compression: &mut BlockCompression, block: &mut Vec<BlockRow>, n: usize) {
    if block.is_empty() {
        return;
    }
    let mut columns: Vec<usize> = block.iter().flat_map(|row| row.own.iter().map(|&(set, _)| n + set)).collect();
    columns.sort_unstable();
    columns.dedup();
    let columns: Vec<usize> = (0..n).chain(columns).collect();
    let mut a = DMatrix::zeros(block.len(), columns.len());
    let mut b = DVector::zeros(block.len());
    for (i, row) in block.drain(..).enumerate() {
        for (j, v) in row.shared.into_iter().enumerate() {
            a[(i, j)] = v;
        }
        for (set, v) in row.own {
            let j = columns.binary_search(&(n + set)).expect("every touched column is in the block");
            a[(i, j)] = v;
        }
        b[i] = row.rhs;
    }
    compression.push(&columns, a, b);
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
        Ok(self.problem.system(ps, self.continuation)?.1)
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamic::DynamicSlocum;
    use crate::flight_model::SteadySlocum;
    use crate::model::FlightParam;
    use crate::profiles::{ProfileRule, detect_profiles, yo_segments};
    use crate::{FitConfig, FlightLog};
    use lsq_solver::NalgebraSvd;

    /// The dense Jacobian and the compressed system give the same step, covariance and
    /// singular values: on the comet log's first six dives (the dynamic model's rows also
    /// depend on the earlier dives' volumes), with a synthetic ADCP row on every tenth sample.
    /// Returns the rows of the compressed system.
    fn compressed_equals_dense<M: crate::SlocumModel>(model: M) -> usize {
        let path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/comet-2016-174/comet-2016-174.csv");
        let log = FlightLog::from_path(&path).expect("the shipped comet log reads");
        let segments: Vec<_> =
            yo_segments(&detect_profiles(&log, &ProfileRule::default())).into_iter().take(6).collect();
        assert_eq!(segments.len(), 6);
        let config = FitConfig::comet_reference();
        let w = log.observed_vertical_speed(config.rho0);
        let mut set_of = vec![segments.len(); log.len()];
        for (k, s) in segments.iter().enumerate().rev() {
            set_of[s.start..=s.end].fill(k);
        }
        let window: Vec<usize> = (0..log.len())
            .filter(|&i| set_of[i] < segments.len() && w[i].is_finite() && (5.0..=40.0).contains(&log.depth_m(i)))
            .collect();
        let fit = [FlightParam::Cd0, FlightParam::Mg];
        let problem = Problem {
            model,
            time_s: &log.time_s,
            inputs: (0..log.len()).map(|i| log.input(i)).collect(),
            w_obs: window.iter().map(|&i| w[i]).collect(),
            set_of: set_of.clone(),
            segment: window.iter().map(|&i| set_of[i]).collect(),
            window: window.clone(),
            per: Some((FlightParam::Vg, segments.len())),
            adcp: (0..window.len()).step_by(10).map(|k| (k, 0.3)).collect(),
            adcp_weight: 2.0,
            fit: &fit,
            initial: config.initial,
        };
        let mut x: Vec<f64> = fit.iter().map(|q| config.initial.get(*q)).collect();
        x.extend(segments.iter().map(|_| config.initial.vg * 1.0001));
        let ps = problem.params_at(&x).unwrap();
        let (r, j) = problem.residuals(&ps, true, false).unwrap();
        let (r2, (a, b)) = problem.system(&ps, false).unwrap();
        assert_eq!(r, r2);
        assert!(a.nrows() < j.nrows() / 50, "{} rows from {}", a.nrows(), j.nrows());
        let names: Vec<String> = (0..x.len()).map(|k| format!("x{k}")).collect();
        let names: Vec<&str> = names.iter().map(String::as_str).collect();
        let dense = NalgebraSvd::new().solve(&j, &(-&r), &names).unwrap();
        let small = NalgebraSvd::new().solve(&a, &b, &names).unwrap();
        for k in 0..x.len() {
            let tol = 1e-9 * (dense.x[k].abs() + dense.cov_unscaled[(k, k)].sqrt() * r.norm());
            assert!((small.x[k] - dense.x[k]).abs() < tol, "step {k}: {} vs {}", small.x[k], dense.x[k]);
            let (c, d) = (small.cov_unscaled[(k, k)], dense.cov_unscaled[(k, k)]);
            assert!((c / d - 1.0).abs() < 1e-9, "variance {k}: {c} vs {d}");
            let (s, t) = (small.scaled_singular_values[k], dense.scaled_singular_values[k]);
            assert!((s - t).abs() < 1e-9 * dense.scaled_singular_values[0], "singular value {k}: {s} vs {t}");
            assert!((a.column(k).norm() / j.column(k).norm() - 1.0).abs() < 1e-12, "column norm {k}");
        }
        a.nrows()
    }

    #[test]
    fn the_compressed_step_is_the_dense_one_for_the_steady_model() {
        // Three rows (C_d0, m_g and the dive's own volume) for each of the six dives.
        assert_eq!(compressed_equals_dense(SteadySlocum), 18);
    }

    #[test]
    fn the_compressed_step_is_the_dense_one_for_the_dynamic_model() {
        // More: a dive that starts without surfacing still feels the volume of the one before.
        assert!(compressed_equals_dense(DynamicSlocum::default()) > 18);
    }
}
