//! ODE integrators behind one trait, all stopping exactly at the input's breakpoints:
//! [`Dop853`] (adaptive, 8th order), [`Dopri5`] (adaptive, 5th order) and [`Rk4`] (fixed step).
//!
//! The ballast fills are piecewise linear, so the right-hand side has kinks; an integrator that
//! steps across a kink loses its order there. Every integrator splits the run at every
//! breakpoint and restarts, and gives outputs at arbitrary times: the adaptive methods by their
//! continuous extensions, RK4 by cubic Hermite interpolation.
use crate::{ModelError, Scalar};
use nalgebra::SVector;

mod dop853;
mod dopri5;
mod rk4;

pub use dop853::Dop853;
pub use dopri5::Dopri5;
pub use rk4::Rk4;

/// A system `dy/dt = f(t, y)` with `N` states of scalar type `T`.
pub trait OdeSystem<T: Scalar, const N: usize> {
    /// The right-hand side.
    fn rhs(&self, t: f64, y: &SVector<T, N>) -> SVector<T, N>;
}

impl<T: Scalar, const N: usize, F> OdeSystem<T, N> for F
where
    F: Fn(f64, &SVector<T, N>) -> SVector<T, N>,
{
    fn rhs(&self, t: f64, y: &SVector<T, N>) -> SVector<T, N> {
        self(t, y)
    }
}

/// Work counters of one integration (stable integers, good for snapshot tests).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Stats {
    /// Accepted steps.
    pub steps: usize,
    /// Rejected steps.
    pub rejected: usize,
    /// Right-hand-side evaluations.
    pub rhs_evals: usize,
}

impl std::ops::AddAssign for Stats {
    fn add_assign(&mut self, o: Self) {
        self.steps += o.steps;
        self.rejected += o.rejected;
        self.rhs_evals += o.rhs_evals;
    }
}

/// An integrator of [`OdeSystem`]s.
pub trait Integrator {
    /// Integrates from `(t0, y0)` to `t_end`, restarting at every breakpoint inside
    /// `(t0, t_end)` and calling `observe(k, t_k, y(t_k))` for each output time `t_k` (sorted,
    /// inside `[t0, t_end]`). Returns the final state and the work counters.
    fn integrate<T: Scalar, const N: usize, S: OdeSystem<T, N>>(
        &self,
        sys: &S,
        t0: f64,
        y0: &SVector<T, N>,
        t_end: f64,
        breakpoints: &[f64],
        outputs: &[f64],
        observe: impl FnMut(usize, f64, &SVector<T, N>),
    ) -> Result<(SVector<T, N>, Stats), ModelError>;
}

/// The most steps (accepted and rejected) one integration may take, for every integrator: the
/// adaptive ones stop with an error when they reach it, RK4 refuses a step that would need more.
pub const MAX_STEPS: usize = 1_000_000;

/// The tightest relative tolerance of the adaptive integrators (rounding of a double is 1.1e-16).
pub const MIN_RTOL: f64 = 1e-14;
/// The tightest absolute tolerance: at 1e-40 the report's run already fails with a step-size
/// underflow, and at 1e-200 the first step is not even a number.
pub const MIN_ATOL: f64 = 1e-30;

/// Tolerances and limits shared by the adaptive integrators.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Control {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// Steps (accepted and rejected) before giving up.
    pub max_steps: usize,
    /// Largest step [s].
    pub h_max: f64,
}

impl Control {
    /// Tolerances below 1 and at least [`MIN_RTOL`] (relative) and [`MIN_ATOL`] (absolute),
    /// no step limit, [`MAX_STEPS`] steps at most.
    pub(crate) fn new(rtol: f64, atol: f64) -> Result<Self, ModelError> {
        for (field, v) in [("rtol", rtol), ("atol", atol)] {
            if !(v.is_finite() && v > 0.0 && v < 1.0) {
                return Err(ModelError::Infeasible { field, value: v, reason: "tolerance must be in (0, 1)".into() });
            }
        }
        for (field, v, min) in [("rtol", rtol, MIN_RTOL), ("atol", atol, MIN_ATOL)] {
            if v < min {
                return Err(ModelError::Infeasible {
                    field,
                    value: v,
                    reason: format!(
                        "tolerance must be at least {min:e}: a tighter one asks for more than a double resolves (the position starts at exactly 0, where only atol bounds the error)"
                    ),
                });
            }
        }
        Ok(Self { rtol, atol, max_steps: MAX_STEPS, h_max: f64::INFINITY })
    }

    /// With a largest step [s].
    pub(crate) fn with_max_step(mut self, h_max: f64) -> Result<Self, ModelError> {
        if h_max.is_nan() || h_max <= 0.0 {
            return Err(ModelError::Infeasible { field: "h_max", value: h_max, reason: "must be positive".into() });
        }
        self.h_max = h_max;
        Ok(self)
    }

    /// With a step budget.
    pub(crate) fn with_max_steps(mut self, n: usize) -> Self {
        self.max_steps = n.max(1);
        self
    }

    /// The first step of a segment of length `span`: the last step of the previous segment,
    /// capped, or `initial()` for the first segment.
    pub(crate) fn first_step(&self, h_prev: Option<f64>, span: f64, initial: impl FnOnce() -> f64) -> f64 {
        match h_prev {
            Some(h) => h.min(span).min(self.h_max),
            None => initial(),
        }
    }

    /// The next step from `t` towards the segment end `b` when the controller asks for `h`:
    /// `(h_step, last)`, cut to land exactly on `b`; an error once the step budget is spent.
    pub(crate) fn step(&self, stats: &Stats, t: f64, b: f64, h: f64) -> Result<(f64, bool), ModelError> {
        if stats.steps + stats.rejected >= self.max_steps {
            return Err(ModelError::Integration {
                t,
                reason: format!("more than {} steps (tolerance too tight or the motion is stiff)", self.max_steps),
            });
        }
        let remaining = b - t;
        let last = h >= remaining * (1.0 - 1e-12);
        Ok((if last { remaining } else { h }, last))
    }
}

/// The segments `[a, b]` between `t0`, the breakpoints strictly inside, and `t_end`.
pub(crate) fn segments(t0: f64, t_end: f64, breakpoints: &[f64]) -> Vec<(f64, f64)> {
    let tiny = 1e-12 * t_end.abs().max(1.0);
    let mut cuts: Vec<f64> = breakpoints.iter().copied().filter(|&b| b > t0 + tiny && b < t_end - tiny).collect();
    cuts.sort_by(f64::total_cmp);
    cuts.dedup_by(|a, b| (*a - *b).abs() <= tiny);
    let mut out = Vec::with_capacity(cuts.len() + 1);
    let mut a = t0;
    for c in cuts.into_iter().chain(std::iter::once(t_end)) {
        out.push((a, c));
        a = c;
    }
    out
}

/// Checks the arguments common to every integrator.
pub(crate) fn check_span(t0: f64, t_end: f64, outputs: &[f64]) -> Result<(), ModelError> {
    if !(t0.is_finite() && t_end.is_finite() && t_end >= t0) {
        return Err(ModelError::Infeasible {
            field: "t_end",
            value: t_end,
            reason: format!("must be finite and not before the start t0 = {t0} s"),
        });
    }
    let tiny = 1e-12 * t_end.abs().max(1.0);
    for (k, &t) in outputs.iter().enumerate() {
        if !(t >= t0 - tiny && t <= t_end + tiny) || (k > 0 && t < outputs[k - 1]) {
            return Err(ModelError::Infeasible {
                field: "output time",
                value: t,
                reason: format!("output times must be sorted and inside [{t0}, {t_end}] s"),
            });
        }
    }
    Ok(())
}

/// Observes the state `y` at the output times from index `next` up to and including `until`;
/// returns the index of the first output not observed.
pub(crate) fn observe_until<T: Scalar, const N: usize>(
    outputs: &[f64],
    mut next: usize,
    until: f64,
    y: &SVector<T, N>,
    observe: &mut impl FnMut(usize, f64, &SVector<T, N>),
) -> usize {
    while next < outputs.len() && outputs[next] <= until {
        observe(next, outputs[next], y);
        next += 1;
    }
    next
}

/// Fails on a non-finite state.
pub(crate) fn check_finite<T: Scalar, const N: usize>(t: f64, y: &SVector<T, N>) -> Result<(), ModelError> {
    if y.iter().all(|v| v.value().is_finite()) {
        Ok(())
    } else {
        Err(ModelError::Integration { t, reason: "the state became non-finite (the motion diverged)".into() })
    }
}

#[cfg(test)]
mod tests;
