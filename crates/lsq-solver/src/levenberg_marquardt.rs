//! Levenberg-Marquardt over a [`Residuals`] problem: one loop for every nonlinear fit.
//!
//! At an accepted point x the problem gives the linear system `A dx ~ b` of its step (the
//! weighted Jacobian and the weighted residuals with the sign that makes `x + dx` the
//! Gauss-Newton point); the loop solves it with [`marquardt_step`] under the [`Damping`]
//! schedule, evaluates the trial point and asks the problem whether to accept it. A rejected
//! trial raises the damping and solves again from the same system; an accepted one relaxes it
//! and linearises anew. What "accept" and "converged" mean stays with the problem (a plain cost
//! decrease, a step below the solver's rounding, a relative cost change), as does anything it
//! updates at an accepted point (re-estimated weights, a finer integration): the loop only
//! orders the work, so a problem's arithmetic is exactly what it would be in a loop of its own.
use crate::damping::{Damping, marquardt_step};
use crate::{LeastSquares, LsqError};
use nalgebra::{DMatrix, DVector};

/// A nonlinear least-squares problem as [`levenberg_marquardt`] sees it.
pub trait Residuals {
    /// What an evaluation at a point holds (the residuals and whatever the system needs).
    type Eval;
    /// The problem's error (a failed linear step or evaluation).
    type Error;

    /// The linear system `(A, b)` of the step at the accepted point `x` with evaluation `eval`:
    /// the step minimises `|A dx - b|` (damped).
    fn system(&mut self, x: &[f64], eval: &Self::Eval) -> Result<(DMatrix<f64>, DVector<f64>), Self::Error>;

    /// Evaluates a trial point; `None` rejects it (outside the problem's domain, or the
    /// evaluation failed).
    fn evaluate(&mut self, x: &[f64]) -> Option<Self::Eval>;

    /// The cost of an evaluation with the problem's current weights.
    fn cost(&self, eval: &Self::Eval) -> f64;

    /// Whether to accept an evaluated trial (default: the cost did not rise).
    fn accept(&self, trial: &Trial<'_>) -> bool {
        trial.trial_cost <= trial.cost
    }

    /// Called when a trial is accepted: returns the evaluation to keep at the new point
    /// (the trial's, or a refreshed one) and whether the fit has converged.
    fn accepted(&mut self, trial: &Trial<'_>, eval: Self::Eval) -> Result<(Self::Eval, bool), Self::Error>;

    /// Called when a trial is rejected: whether the current point counts as converged
    /// (default: never).
    fn converged_on_rejection(&self, _trial: &Trial<'_>) -> bool {
        false
    }

    /// The problem's error for a failed linear step.
    fn step_error(&self, error: LsqError) -> Self::Error;
}

/// A trial step as the problem judges it.
#[derive(Debug, Clone, Copy)]
pub struct Trial<'a> {
    /// The current (accepted) point.
    pub x: &'a [f64],
    /// The trial point `x + step`.
    pub next: &'a [f64],
    /// The step from it.
    pub step: &'a DVector<f64>,
    /// The damping of the step (0: the Gauss-Newton step).
    pub lambda: f64,
    /// The cost at the current point.
    pub cost: f64,
    /// The cost at the trial point, with the same weights (infinite when it has none).
    pub trial_cost: f64,
}

/// What limits the work of a fit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Budget {
    /// At most this many linearisations (each with its rejected trials).
    Steps(usize),
    /// At most this many trials, accepted or rejected.
    Trials(usize),
}

/// The settings of the loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LmSettings {
    /// The iteration limit.
    pub budget: Budget,
    /// Smallest column scale of the damping rows (a zero column keeps a positive one).
    pub column_floor: Option<f64>,
}

/// Why the loop stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stop {
    /// The problem declared convergence.
    Converged,
    /// The budget ran out.
    Budget,
    /// A trial was rejected at the largest damping.
    DampingExhausted,
}

/// Where the loop stopped.
#[derive(Debug, Clone)]
pub struct LmOutcome<E> {
    /// The last accepted point.
    pub x: Vec<f64>,
    /// Its evaluation.
    pub eval: E,
    /// Its cost.
    pub cost: f64,
    /// Linearisations made.
    pub steps: usize,
    /// Trials made (accepted and rejected).
    pub trials: usize,
    /// Why it stopped.
    pub stop: Stop,
}

impl<E> LmOutcome<E> {
    /// Whether the problem declared convergence.
    pub fn converged(&self) -> bool {
        self.stop == Stop::Converged
    }
}

/// Levenberg-Marquardt from `x0` (evaluated as `start`), every linear step solved by
/// `solver` with the column names `names`.
pub fn levenberg_marquardt<P: Residuals, S: LeastSquares>(
    problem: &mut P,
    solver: &S,
    names: &[&str],
    x0: Vec<f64>,
    start: P::Eval,
    settings: &LmSettings,
) -> Result<LmOutcome<P::Eval>, P::Error> {
    let (mut x, mut eval) = (x0, start);
    let mut cost = problem.cost(&eval);
    let mut damping = Damping::default();
    let (mut steps, mut trials) = (0usize, 0usize);
    let stop = 'outer: loop {
        if let Budget::Steps(n) = settings.budget
            && steps >= n
        {
            break Stop::Budget;
        }
        steps += 1;
        let (a, b) = problem.system(&x, &eval)?;
        let d: Vec<f64> = a
            .column_iter()
            .map(|c| match settings.column_floor {
                Some(floor) => c.norm().max(floor),
                None => c.norm(),
            })
            .collect();
        loop {
            if let Budget::Trials(n) = settings.budget
                && trials >= n
            {
                break 'outer Stop::Budget;
            }
            trials += 1;
            let lambda = damping.lambda();
            let step = marquardt_step(solver, &a, &b, &d, lambda, names).map_err(|e| problem.step_error(e))?;
            let next_x: Vec<f64> = x.iter().zip(step.iter()).map(|(v, s)| v + s).collect();
            let next = problem.evaluate(&next_x);
            let trial_cost = next.as_ref().map_or(f64::INFINITY, |e| problem.cost(e));
            let trial = Trial { x: &x, next: &next_x, step: &step, lambda, cost, trial_cost };
            match next {
                Some(e) if problem.accept(&trial) => {
                    let (e, converged) = problem.accepted(&trial, e)?;
                    (x, eval) = (next_x, e);
                    cost = problem.cost(&eval);
                    damping.relax();
                    if converged {
                        break 'outer Stop::Converged;
                    }
                    break;
                }
                _ => {
                    if problem.converged_on_rejection(&trial) {
                        break 'outer Stop::Converged;
                    }
                    if !damping.raise() {
                        break 'outer Stop::DampingExhausted;
                    }
                }
            }
        }
    };
    Ok(LmOutcome { x, eval, cost, steps, trials, stop })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::NalgebraSvd;

    /// r_i(x) = x0 exp(x1 t_i) - y_i: the exponential fit every textbook starts with, data
    /// from x = (2, -0.5) without noise, so the minimiser is known exactly.
    struct Exponential {
        t: Vec<f64>,
        y: Vec<f64>,
    }

    impl Exponential {
        fn new() -> Self {
            let t: Vec<f64> = (0..20).map(|i| 0.25 * i as f64).collect();
            let y = t.iter().map(|t| 2.0 * (-0.5 * t).exp()).collect();
            Self { t, y }
        }
        fn residuals(&self, x: &[f64]) -> DVector<f64> {
            DVector::from_iterator(self.t.len(), self.t.iter().zip(&self.y).map(|(t, y)| x[0] * (x[1] * t).exp() - y))
        }
    }

    impl Residuals for Exponential {
        type Eval = DVector<f64>;
        type Error = LsqError;
        fn system(&mut self, x: &[f64], r: &DVector<f64>) -> Result<(DMatrix<f64>, DVector<f64>), LsqError> {
            let j = DMatrix::from_fn(self.t.len(), 2, |i, k| {
                let e = (x[1] * self.t[i]).exp();
                if k == 0 { e } else { x[0] * self.t[i] * e }
            });
            Ok((j, -r))
        }
        fn evaluate(&mut self, x: &[f64]) -> Option<DVector<f64>> {
            Some(self.residuals(x))
        }
        fn cost(&self, r: &DVector<f64>) -> f64 {
            r.norm_squared()
        }
        fn accepted(&mut self, t: &Trial<'_>, r: DVector<f64>) -> Result<(DVector<f64>, bool), LsqError> {
            Ok((r, t.step.amax() < 1e-12))
        }
        fn step_error(&self, e: LsqError) -> LsqError {
            e
        }
    }

    /// From far off (x1 of the wrong sign) the loop reaches the exact minimiser.
    #[test]
    fn an_exponential_fit_converges_to_the_data_generating_point() {
        let mut p = Exponential::new();
        let x0 = vec![1.0, 0.3];
        let start = p.residuals(&x0);
        let settings = LmSettings { budget: Budget::Steps(100), column_floor: None };
        let out = levenberg_marquardt(&mut p, &NalgebraSvd::new(), &["a", "b"], x0, start, &settings).unwrap();
        assert!(out.converged(), "{:?}", out.stop);
        assert!((out.x[0] - 2.0).abs() < 1e-12 && (out.x[1] + 0.5).abs() < 1e-12, "{:?}", out.x);
        assert!(out.trials >= out.steps && out.cost < 1e-24);
    }

    /// A budget of trials stops the loop after exactly that many, not converged.
    #[test]
    fn a_trial_budget_is_exact() {
        let mut p = Exponential::new();
        let x0 = vec![1.0, 0.3];
        let start = p.residuals(&x0);
        let settings = LmSettings { budget: Budget::Trials(2), column_floor: Some(1e-300) };
        let out = levenberg_marquardt(&mut p, &NalgebraSvd::new(), &["a", "b"], x0, start, &settings).unwrap();
        assert_eq!((out.trials, out.stop), (2, Stop::Budget));
    }

    /// A problem that rejects every trial walks the whole damping schedule once: the
    /// Gauss-Newton trial and the 16 damped ones, then stops.
    #[test]
    fn rejections_exhaust_the_damping_after_seventeen_trials() {
        struct Never(Exponential);
        impl Residuals for Never {
            type Eval = DVector<f64>;
            type Error = LsqError;
            fn system(&mut self, x: &[f64], r: &DVector<f64>) -> Result<(DMatrix<f64>, DVector<f64>), LsqError> {
                self.0.system(x, r)
            }
            fn evaluate(&mut self, x: &[f64]) -> Option<DVector<f64>> {
                self.0.evaluate(x)
            }
            fn cost(&self, r: &DVector<f64>) -> f64 {
                r.norm_squared()
            }
            fn accept(&self, _: &Trial<'_>) -> bool {
                false
            }
            fn accepted(&mut self, _: &Trial<'_>, r: DVector<f64>) -> Result<(DVector<f64>, bool), LsqError> {
                Ok((r, false))
            }
            fn step_error(&self, e: LsqError) -> LsqError {
                e
            }
        }
        let mut p = Never(Exponential::new());
        let x0 = vec![1.0, 0.3];
        let start = p.0.residuals(&x0);
        let settings = LmSettings { budget: Budget::Steps(100), column_floor: None };
        let out = levenberg_marquardt(&mut p, &NalgebraSvd::new(), &["a", "b"], x0.clone(), start, &settings).unwrap();
        assert_eq!((out.steps, out.trials, out.stop, out.x), (1, 17, Stop::DampingExhausted, x0));
    }
}
