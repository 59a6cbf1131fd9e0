//! Compass search (Kolda, Lewis and Torczon, *Optimization by direct search*, SIAM Review 45,
//! 2003) at a fixed total duration: it finishes what the gradient steps leave where a bound or
//! |alpha| blocks them.
use crate::DesignError;
use crate::refine::problem::{Origin, Point, RefineProblem};
use rayon::prelude::*;

/// The compass search and its settings: every single-variable move (stage times in opposite
/// pairs, keeping the total) of `h` times the variable's range is evaluated in parallel, the
/// best improvement accepted and `h` grown; `h` shrinks when none improves, down to `smallest`.
/// Every accepted move is feasible and lowers the cost.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Compass {
    /// The most sweeps.
    pub sweeps: usize,
    /// The first step, as a fraction of each variable's range.
    pub initial: f64,
    /// The factor of the step after an improvement.
    pub growth: f64,
    /// The largest step.
    pub largest: f64,
    /// The factor of the step after a sweep without improvement.
    pub shrink: f64,
    /// The smallest step: a sweep at it without improvement ends the search.
    pub smallest: f64,
}

impl Compass {
    /// The search of at most `sweeps` sweeps, from 1e-2 of the ranges, doubled up to 5e-2 on an
    /// improvement, quartered down to 1e-4 without one.
    pub(crate) fn new(sweeps: usize) -> Self {
        Self { sweeps, initial: 1e-2, growth: 2.0, largest: 5e-2, shrink: 0.25, smallest: 1e-4 }
    }

    /// Searches from `p` at its total duration.
    pub(crate) fn run(&self, problem: &impl RefineProblem, mut p: Point) -> Result<Point, DesignError> {
        let layout = problem.layout();
        let origin = Origin::of(&p.result);
        let times = layout.stage_times();
        let mut h = self.initial;
        for _ in 0..self.sweeps {
            let mut moves: Vec<Vec<f64>> = Vec::new();
            for sign in [1.0, -1.0] {
                for i in times.clone() {
                    for j in times.clone() {
                        if i != j {
                            let mut y = p.x.clone();
                            y[i] += sign * h * layout.range(i);
                            y[j] -= sign * h * layout.range(j);
                            moves.push(y);
                        }
                    }
                }
                for i in layout.others() {
                    let mut y = p.x.clone();
                    y[i] = (y[i] + sign * h * layout.range(i)).clamp(layout.lo(i), layout.hi(i));
                    moves.push(y);
                }
            }
            moves.retain(|y| {
                times.clone().all(|k| y[k] >= layout.lo(k) - 1e-9 && y[k] <= layout.hi(k) + 1e-9) && y != &p.x
            });
            let tried: Vec<Result<Option<Point>, DesignError>> =
                moves.par_iter().map(|y| problem.eval(y, origin)).collect();
            let mut best: Option<Point> = None;
            for t in tried {
                if let Some(q) = t?
                    && q.cost < p.cost
                    && best.as_ref().is_none_or(|b| q.cost < b.cost)
                {
                    best = Some(q);
                }
            }
            match best {
                Some(q) => {
                    p = q;
                    h = (self.growth * h).min(self.largest);
                }
                None if h > self.smallest => h *= self.shrink,
                None => break,
            }
        }
        Ok(p)
    }
}
