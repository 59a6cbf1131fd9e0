//! Spectral projected gradient (Birgin, Martinez and Raydan, *Nonmonotone spectral projected
//! gradient methods on convex sets*, SIAM J. Optim. 10, 2000) at a fixed total duration, in
//! variables scaled to their ranges: the trial point is the projection of `x - lambda D grad J`
//! onto the bounds (`D` the squared ranges), `lambda` the Barzilai-Borwein step of the last two
//! iterates, halved until the Armijo condition holds and every constraint (|alpha|, depth) holds
//! on the re-simulated run. Near the |alpha| limit the step's component along the gradient of
//! |alpha| is removed (Rosen's gradient projection).
use crate::DesignError;
use crate::refine::physical::PhysicalProblem;
use crate::refine::problem::{Origin, Point, RefineProblem};

/// The spectral projected gradient solver and its settings.
#[derive(Debug, Clone, Copy)]
pub(crate) struct SpectralProjectedGradient {
    /// The first step, as a fraction of the ranges along the gradient's largest component.
    pub first_step: f64,
    /// Armijo's fraction of the predicted decrease a step must achieve.
    pub armijo: f64,
    /// The most trials of one iteration (each after the step is scaled by `backtrack`).
    pub backtracks: usize,
    /// The factor of the step after a rejected trial.
    pub backtrack: f64,
    /// The smallest Barzilai-Borwein step, as a fraction of the largest (the inverse largest
    /// component of the gradient).
    pub min_step: f64,
    /// How close to the |alpha| limit (deg) a step is slid along the constraint.
    pub alpha_band_deg: f64,
    /// The part of the gradient of |alpha| (normalised, times the step's length) subtracted from
    /// a slid step, to move it away from the constraint.
    pub slide: f64,
}

impl Default for SpectralProjectedGradient {
    fn default() -> Self {
        Self {
            first_step: 0.25,
            armijo: 1e-4,
            backtracks: 10,
            backtrack: 0.5,
            min_step: 1e-6,
            alpha_band_deg: 0.5,
            slide: 0.1,
        }
    }
}

impl SpectralProjectedGradient {
    /// Iterates from `p` at its total duration for at most `iterations` gradients; returns the
    /// best point and the gradients used.
    pub(crate) fn run(
        &self,
        problem: &PhysicalProblem<'_>,
        mut p: Point,
        iterations: usize,
    ) -> Result<(Point, usize), DesignError> {
        let layout = problem.layout();
        let m = layout.len();
        let total = p.result.duration;
        let origin = Origin::of(&p.result);
        let limit = problem.alpha_limit();
        // Scaled variables u_i = x_i / range_i: gradients in u are g_i range_i.
        let scaled = |g: &[f64]| -> Vec<f64> { (0..m).map(|i| g[i] * layout.range(i)).collect() };
        let inf_norm = |v: &[f64]| v.iter().fold(0.0f64, |a, b| a.max(b.abs()));
        let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
        let mut used = 0;
        let (g, a) = problem.gradient(&p.x)?;
        let (mut gu, mut au) = (scaled(&g), scaled(&a));
        used += 1;
        // First step: a fraction of the ranges along the largest component.
        let mut lambda = self.first_step / inf_norm(&gu).max(1e-300);
        while used < iterations {
            let d = self.direction(problem, &p, &gu, &au, limit);
            let mut accepted = None;
            for _ in 0..self.backtracks {
                let mut trial: Vec<f64> = (0..m).map(|i| p.x[i] + lambda * d[i] * layout.range(i)).collect();
                layout.project(&mut trial, total);
                // Armijo on the projected step: J(trial) <= J(x) + armijo g.(trial - x).
                let step: Vec<f64> = (0..m).map(|i| (trial[i] - p.x[i]) / layout.range(i)).collect();
                let slope = dot(&gu, &step);
                if slope >= 0.0 {
                    break; // no descent left along the projected direction
                }
                if let Some(q) = problem.eval(&trial, origin)?
                    && q.cost <= p.cost + self.armijo * slope
                    && q.cost < p.cost
                {
                    accepted = Some(q);
                    break;
                }
                lambda *= self.backtrack;
            }
            let Some(q) = accepted else { break };
            let (g, a) = problem.gradient(&q.x)?;
            let (gq, aq) = (scaled(&g), scaled(&a));
            used += 1;
            // Barzilai-Borwein: lambda = s.s / s.y in the scaled variables.
            let s: Vec<f64> = (0..m).map(|i| (q.x[i] - p.x[i]) / layout.range(i)).collect();
            let y: Vec<f64> = (0..m).map(|i| gq[i] - gu[i]).collect();
            let (ss, sy) = (dot(&s, &s), dot(&s, &y));
            let cap = 1.0 / inf_norm(&gq).max(1e-300);
            lambda = if sy > 0.0 { (ss / sy).clamp(self.min_step * cap, cap) } else { cap };
            p = q;
            gu = gq;
            au = aq;
        }
        Ok((p, used))
    }

    /// The search direction in scaled variables: steepest descent on the variables free to
    /// move (not at a bound it pushes against); when |alpha| is within `alpha_band_deg` of its
    /// limit and the descent would raise it, its component along the gradient of |alpha| is
    /// removed and a small part (`slide`) of the opposite added (Rosen's gradient projection for
    /// the one nonlinear constraint), so steps slide along the constraint instead of into it.
    fn direction(&self, problem: &PhysicalProblem<'_>, p: &Point, gu: &[f64], au: &[f64], limit: f64) -> Vec<f64> {
        let layout = problem.layout();
        let m = layout.len();
        let at_lo = |i: usize| p.x[i] <= layout.lo(i) + 1e-12 * layout.range(i);
        let at_hi = |i: usize| p.x[i] >= layout.hi(i) - 1e-12 * layout.range(i);
        let free = |i: usize, v: f64| !((v < 0.0 && at_lo(i)) || (v > 0.0 && at_hi(i)));
        let mut d: Vec<f64> = (0..m).map(|i| if free(i, -gu[i]) { -gu[i] } else { 0.0 }).collect();
        let alpha = p.result.max_abs_alpha_deg.to_radians();
        let a: Vec<f64> = (0..m).map(|i| if free(i, -gu[i]) { au[i] } else { 0.0 }).collect();
        let aa: f64 = a.iter().map(|v| v * v).sum();
        let da: f64 = d.iter().zip(&a).map(|(x, y)| x * y).sum();
        if alpha > limit - self.alpha_band_deg.to_radians() && da > 0.0 && aa > 0.0 {
            let norm = d.iter().map(|v| v * v).sum::<f64>().sqrt();
            let slid: Vec<f64> =
                (0..m).map(|i| d[i] - (da / aa) * a[i] - self.slide * norm * a[i] / aa.sqrt()).collect();
            // Only if it still descends (else the constraint's and the cost's gradients are
            // nearly parallel: keep steepest descent and let the backtracking find feasibility).
            if slid.iter().zip(gu).map(|(x, g)| x * g).sum::<f64>() < 0.0 {
                d = slid;
            }
        }
        d
    }
}
