//! The refinement of the physical problem from several finalists of the search in parallel
//! (multi-start): the spectral projected gradient at a fixed total duration, the total duration
//! as an outer discrete choice on the sample grid, and a compass search finishing the best.
use crate::problem::DesignProblem;
use crate::refine::compass::Compass;
use crate::refine::objective::Objective;
use crate::refine::physical::PhysicalProblem;
use crate::refine::problem::{Origin, Point, RefineProblem};
use crate::refine::spg::SpectralProjectedGradient;
use crate::result::DesignResult;
use crate::{DesignConfig, DesignError};
use rayon::prelude::*;

/// The multi-start refinement and its settings.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Multistart {
    /// The inner solver, at a fixed total duration.
    pub inner: SpectralProjectedGradient,
    /// The most gradients of one start's refinement, over all its inner runs.
    pub iterations: usize,
    /// The moves of the total duration tried after an inner run (sample intervals, each up and
    /// down, the first improvement accepted).
    pub duration_steps: [usize; 4],
    /// The search finishing the best refined start.
    pub polish: Compass,
}

impl Multistart {
    /// The refinement of `search.refine_iterations` gradients per start and
    /// `search.polish_sweeps` compass sweeps; the total duration moved by 8, 4, 2, 1 samples.
    pub(crate) fn new(cfg: &DesignConfig) -> Self {
        Self {
            inner: SpectralProjectedGradient::default(),
            iterations: cfg.search.refine_iterations,
            duration_steps: [8, 4, 2, 1],
            polish: Compass::new(cfg.search.polish_sweeps),
        }
    }

    /// The refinement of one start: inner refinement, then the outer search over the total
    /// duration, until neither improves or the gradient budget is spent.
    fn refine_start(&self, problem: &PhysicalProblem<'_>, start: &DesignResult) -> Result<Point, DesignError> {
        let layout = problem.layout();
        let dt = problem.sample_interval();
        let samples = problem.samples();
        let stages: Vec<_> = start.stages.iter().map(|s| s.stage).collect();
        let mut x = layout.of_stages(&stages);
        let origin = Origin::of(start);
        // The start's total on the sample grid (the search's stage times usually are).
        let m0 = ((start.duration / dt).round() as usize).clamp(samples.0, samples.1);
        layout.project(&mut x, m0 as f64 * dt);
        let Some(mut best) = problem.eval(&x, origin)? else {
            // Moving the start onto the sample grid broke a constraint: keep the start as it is.
            return problem.eval_as_is(start);
        };
        let mut budget = self.iterations;
        loop {
            let (p, used) = self.inner.run(problem, best, budget)?;
            best = p;
            budget = budget.saturating_sub(used);
            let m = (best.result.duration / dt).round() as usize;
            let mut moved = None;
            'outer: for step in self.duration_steps {
                for up in [true, false] {
                    let Some(m2) = (if up { m.checked_add(step) } else { m.checked_sub(step) }) else { continue };
                    if m2 < samples.0 || m2 > samples.1 {
                        continue;
                    }
                    let total = m2 as f64 * dt;
                    let scale = total / best.result.duration;
                    let mut trial = best.x.clone();
                    for t in &mut trial[layout.stage_times()] {
                        *t *= scale;
                    }
                    layout.project(&mut trial, total);
                    if let Some(q) = problem.eval(&trial, origin)?
                        && q.cost < best.cost
                    {
                        moved = Some(q);
                        break 'outer;
                    }
                }
            }
            match moved {
                Some(q) => best = q,
                None => break,
            }
            if budget == 0 {
                break;
            }
        }
        Ok(best)
    }

    /// Refines every start in parallel and returns the best design (ties: the earlier start)
    /// and its objective, finished by the compass search. The search cost of the result is the
    /// best start's nominal cost.
    pub(crate) fn run(
        &self,
        problem: &PhysicalProblem<'_>,
        starts: &[DesignResult],
    ) -> Result<(DesignResult, f64), DesignError> {
        let search_cost = starts.iter().map(|s| s.cost).fold(f64::INFINITY, f64::min);
        let refined: Vec<Result<Point, DesignError>> =
            starts.par_iter().map(|s| self.refine_start(problem, s)).collect();
        let mut best: Option<Point> = None;
        for r in refined {
            let p = r?;
            if best.as_ref().is_none_or(|b| p.cost < b.cost) {
                best = Some(p);
            }
        }
        let best = best.ok_or_else(|| DesignError::Infeasible { reason: "no start to refine".into() })?;
        let best = self.polish.run(problem, best)?;
        let mut result = best.result;
        result.search_cost = search_cost;
        Ok((result, best.cost))
    }
}

/// Refines every start of the physical problem for `objective` ([`Multistart`]).
pub(crate) fn refine_all(
    problem: &DesignProblem,
    objective: &Objective<'_>,
    cfg: &DesignConfig,
    starts: Vec<DesignResult>,
) -> Result<(DesignResult, f64), DesignError> {
    let n = starts.first().map_or(0, |s| s.stages.len());
    let physical = PhysicalProblem::new(problem, objective, cfg, n);
    Multistart::new(cfg).run(&physical, &starts)
}
