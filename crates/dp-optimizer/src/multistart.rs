//! Refinement of the physical problem: every continuous variable of every stage (stage time,
//! fore and aft command, rate) with exact gradients, the total duration as an outer discrete
//! choice on the sample grid, from several finalists of the search in parallel (multi-start).
//!
//! **Variables and bounds.** `x = (T_1..T_n, f_1..f_n, a_1..a_n, r_1..r_n)`: stage times in
//! `[t_min, t_max]`, commands in the engine's box `[trim - a_max, trim + a_max] ∩ [0, capacity]`,
//! rates in `[r_min, r_max]`. At a fixed total duration `T` (a whole number of sample intervals)
//! the stage times also satisfy `sum T_k = T`: the samples are then fixed and the cost is a
//! continuous, piecewise smooth function of `x`.
//!
//! **Inner problem (fixed `T`).** Spectral projected gradient (Birgin, Martinez and Raydan,
//! *Nonmonotone spectral projected gradient methods on convex sets*, SIAM J. Optim. 10, 2000)
//! in variables scaled to their ranges: the trial point is the projection of
//! `x - lambda D grad J` onto the bounds (`D` the squared ranges), `lambda` the
//! Barzilai-Borwein step of the last two iterates, halved until the Armijo condition holds and
//! every constraint (|alpha|, depth) holds on the re-simulated run. The gradient is exact (of the
//! integration at the search's tolerance): one dual-number propagation of the sensitivities per
//! variable, which also gives the derivative of the largest |alpha|; near the |alpha| limit the
//! step's component along that gradient is removed (Rosen's gradient projection).
//!
//! **Outer problem (`T`).** A change of the total duration adds or removes a sample, a jump of
//! the cost, so `T` is searched on the sample grid: from the refined design, `T +- 8, 4, 2, 1`
//! samples with the stage times moved proportionally (and projected); the first improvement is
//! accepted and refined again. The best refined start is finished by a compass search. Every
//! accepted point is feasible and lowers the cost, so the result is never worse than its start.
use crate::beam::{DesignResult, Setup, StageRecord};
use crate::decision::{StageChoice, command_box, schedule_of_stages};
use crate::refine::{DesignFills, project_durations};
use crate::{DesignConfig, DesignError};
use num_dual::Dual64;
use rayon::prelude::*;
use sensitivity::{FisherInfo, information_directional};

/// What the refinement minimises.
pub(crate) enum Objective<'a> {
    /// The criterion at the nominal coefficients.
    Nominal,
    /// The mean of the criterion over coefficient samples (each a setup of its own vehicle).
    Mean(&'a [Setup]),
}

/// A feasible point of the refinement.
#[derive(Clone)]
struct Point {
    x: Vec<f64>,
    /// The objective (nominal cost, or the mean over the samples).
    cost: f64,
    /// The design at `x`, evaluated at the nominal coefficients.
    result: DesignResult,
}

/// The fixed data of one refinement.
pub(crate) struct Problem<'a> {
    setup: &'a Setup,
    objective: &'a Objective<'a>,
    cfg: &'a DesignConfig,
    n: usize,
    lo: Vec<f64>,
    hi: Vec<f64>,
    /// The range of the total duration in sample intervals.
    samples: (usize, usize),
}

impl<'a> Problem<'a> {
    /// The problem of `n` stages.
    pub(crate) fn new(setup: &'a Setup, objective: &'a Objective<'a>, cfg: &'a DesignConfig, n: usize) -> Self {
        let b = &cfg.bounds;
        let (fore, aft) = (
            command_box(setup.trim.0, b.command_range_kg, setup.capacity),
            command_box(setup.trim.1, b.command_range_kg, setup.capacity),
        );
        let per = [(b.min_stage_s, b.max_stage_s), fore, aft, (b.min_rate_g_per_s * 1e-3, b.max_rate_g_per_s * 1e-3)];
        let lo = (0..4 * n).map(|i| per[i / n].0).collect();
        let hi = (0..4 * n).map(|i| per[i / n].1).collect();
        let dt = cfg.experiment.sample_interval_s;
        let longest = cfg.constraints.max_duration_s.unwrap_or(f64::INFINITY).min(n as f64 * b.max_stage_s);
        let samples = ((n as f64 * b.min_stage_s / dt - 1e-9).ceil() as usize, (longest / dt + 1e-9).floor() as usize);
        Self { setup, objective, cfg, n, lo, hi, samples }
    }

    fn range(&self, i: usize) -> f64 {
        (self.hi[i] - self.lo[i]).max(1e-12)
    }

    fn stages(&self, x: &[f64]) -> Vec<StageChoice> {
        let n = self.n;
        (0..n)
            .map(|k| StageChoice { duration: x[k], fore_cmd: x[n + k], aft_cmd: x[2 * n + k], rate: x[3 * n + k] })
            .collect()
    }

    /// `x` projected onto the bounds with total duration `total`.
    fn project(&self, x: &mut [f64], total: f64) {
        let n = self.n;
        for i in n..4 * n {
            x[i] = x[i].clamp(self.lo[i], self.hi[i]);
        }
        let b: Vec<(f64, f64)> = (0..n).map(|k| (self.lo[k], self.hi[k])).collect();
        project_durations(&mut x[..n], &b, total);
    }

    /// The point at `x`, or `None` when a constraint fails.
    fn eval(&self, x: &[f64], search_cost: f64, evaluations: usize) -> Result<Option<Point>, DesignError> {
        let stages = self.stages(x);
        let (schedule, duration) = schedule_of_stages(&stages, self.setup.capacity)?;
        let e = self.setup.evaluate(self.cfg, &schedule, duration)?;
        if !e.constraints_ok {
            return Ok(None);
        }
        let cost = match self.objective {
            Objective::Nominal => e.cost,
            Objective::Mean(samples) => {
                let costs: Vec<Result<f64, DesignError>> =
                    samples.par_iter().map(|s| s.evaluate(self.cfg, &schedule, duration).map(|e| e.cost)).collect();
                let mut sum = 0.0;
                for c in costs {
                    sum += c?;
                }
                sum / samples.len() as f64
            }
        };
        let records =
            stages.iter().map(|&stage| StageRecord { stage, decision: None, partial_cost: f64::NAN }).collect();
        let mut result = DesignResult::new(records, schedule, duration, e, evaluations);
        result.search_cost = search_cost;
        Ok(Some(Point { x: x.to_vec(), cost, result }))
    }

    /// The exact gradient of the objective at `x` and that of the largest |alpha| at the
    /// nominal coefficients (rad): one dual-seeded propagation per variable and setup, in
    /// parallel, summed in a fixed order. It integrates at the search's tolerance (a descent
    /// direction needs no more; every step is accepted on costs at the final tolerance).
    pub(crate) fn gradient(&self, x: &[f64]) -> Result<(Vec<f64>, Vec<f64>), DesignError> {
        // Setup 0 is the nominal one (its alpha is the constraint's); the objective's follow.
        let mut setups: Vec<&Setup> = vec![self.setup];
        if let Objective::Mean(s) = self.objective {
            setups.extend(s.iter());
        }
        let m = 4 * self.n;
        let parts: Vec<Result<(f64, f64), DesignError>> = (0..m * setups.len())
            .into_par_iter()
            .map(|job| {
                let (s, i) = (setups[job / m], job % m);
                let v = |j: usize| if j == i { Dual64::new(x[j], 1.0) } else { Dual64::from(x[j]) };
                let n = self.n;
                let vars: Vec<(Dual64, Dual64, Dual64, Dual64)> =
                    (0..n).map(|k| (v(k), v(n + k), v(2 * n + k), v(3 * n + k))).collect();
                let fills = DesignFills::with_commands(&vars, s.trim);
                let d = information_directional(&s.search, &s.y0(), &fills)?;
                let fim = FisherInfo::new(s.search.names(), s.search.nominal(), d.info, d.samples);
                Ok((s.criterion.derivative(&fim, &d.d_info)?, d.d_max_abs_alpha))
            })
            .collect();
        let (mut g, mut a) = (vec![0.0; m], vec![0.0; m]);
        let objective_setups = if setups.len() == 1 { 1 } else { setups.len() - 1 };
        for (job, p) in parts.into_iter().enumerate() {
            let (dj, da) = p?;
            if job < m {
                a[job] = da;
            }
            if setups.len() == 1 || job >= m {
                g[job % m] += dj / objective_setups as f64;
            }
        }
        Ok((g, a))
    }

    /// Spectral projected gradient at the fixed total duration of `p`, for at most `iterations`
    /// gradients; returns the best point and the gradients used.
    fn inner(&self, mut p: Point, iterations: usize) -> Result<(Point, usize), DesignError> {
        let m = 4 * self.n;
        let total = p.result.duration;
        let (search_cost, evaluations) = (p.result.search_cost, p.result.evaluations);
        let c = &self.cfg.constraints;
        let limit = (c.max_abs_alpha_deg - c.alpha_margin_deg).to_radians();
        // Scaled variables u_i = x_i / range_i: gradients in u are g_i range_i.
        let scaled = |g: &[f64]| -> Vec<f64> { (0..m).map(|i| g[i] * self.range(i)).collect() };
        let inf_norm = |v: &[f64]| v.iter().fold(0.0f64, |a, b| a.max(b.abs()));
        let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
        let mut used = 0;
        let (g, a) = self.gradient(&p.x)?;
        let (mut gu, mut au) = (scaled(&g), scaled(&a));
        used += 1;
        // First step: a quarter of the ranges along the largest component.
        let mut lambda = 0.25 / inf_norm(&gu).max(1e-300);
        while used < iterations {
            let d = self.direction(&p, &gu, &au, limit);
            let mut accepted = None;
            for _ in 0..10 {
                let mut trial: Vec<f64> = (0..m).map(|i| p.x[i] + lambda * d[i] * self.range(i)).collect();
                self.project(&mut trial, total);
                // Armijo on the projected step: J(trial) <= J(x) + 1e-4 g.(trial - x).
                let step: Vec<f64> = (0..m).map(|i| (trial[i] - p.x[i]) / self.range(i)).collect();
                let slope = dot(&gu, &step);
                if slope >= 0.0 {
                    break; // no descent left along the projected direction
                }
                if let Some(q) = self.eval(&trial, search_cost, evaluations)?
                    && q.cost <= p.cost + 1e-4 * slope
                    && q.cost < p.cost
                {
                    accepted = Some(q);
                    break;
                }
                lambda *= 0.5;
            }
            let Some(q) = accepted else { break };
            let (g, a) = self.gradient(&q.x)?;
            let (gq, aq) = (scaled(&g), scaled(&a));
            used += 1;
            // Barzilai-Borwein: lambda = s.s / s.y in the scaled variables.
            let s: Vec<f64> = (0..m).map(|i| (q.x[i] - p.x[i]) / self.range(i)).collect();
            let y: Vec<f64> = (0..m).map(|i| gq[i] - gu[i]).collect();
            let (ss, sy) = (dot(&s, &s), dot(&s, &y));
            let cap = 1.0 / inf_norm(&gq).max(1e-300);
            lambda = if sy > 0.0 { (ss / sy).clamp(1e-6 * cap, cap) } else { cap };
            p = q;
            gu = gq;
            au = aq;
        }
        Ok((p, used))
    }

    /// The search direction in scaled variables: steepest descent on the variables free to
    /// move (not at a bound it pushes against); when |alpha| is within 0.5 deg of its limit
    /// and the descent would raise it, its component along the gradient of |alpha| is removed
    /// and a small part of the opposite added (Rosen's gradient projection for the one
    /// nonlinear constraint), so steps slide along the constraint instead of into it.
    fn direction(&self, p: &Point, gu: &[f64], au: &[f64], limit: f64) -> Vec<f64> {
        let m = 4 * self.n;
        let at_lo = |i: usize| p.x[i] <= self.lo[i] + 1e-12 * self.range(i);
        let at_hi = |i: usize| p.x[i] >= self.hi[i] - 1e-12 * self.range(i);
        let free = |i: usize, v: f64| !((v < 0.0 && at_lo(i)) || (v > 0.0 && at_hi(i)));
        let mut d: Vec<f64> = (0..m).map(|i| if free(i, -gu[i]) { -gu[i] } else { 0.0 }).collect();
        let alpha = p.result.max_abs_alpha_deg.to_radians();
        let a: Vec<f64> = (0..m).map(|i| if free(i, -gu[i]) { au[i] } else { 0.0 }).collect();
        let aa: f64 = a.iter().map(|v| v * v).sum();
        let da: f64 = d.iter().zip(&a).map(|(x, y)| x * y).sum();
        if alpha > limit - 0.5f64.to_radians() && da > 0.0 && aa > 0.0 {
            let norm = d.iter().map(|v| v * v).sum::<f64>().sqrt();
            let slid: Vec<f64> = (0..m).map(|i| d[i] - (da / aa) * a[i] - 0.1 * norm * a[i] / aa.sqrt()).collect();
            // Only if it still descends (else the constraint's and the cost's gradients are
            // nearly parallel: keep steepest descent and let the backtracking find feasibility).
            if slid.iter().zip(gu).map(|(x, g)| x * g).sum::<f64>() < 0.0 {
                d = slid;
            }
        }
        d
    }

    /// The refinement of one start: inner refinement, then the outer search over the total
    /// duration, until neither improves or the gradient budget is spent.
    fn refine(&self, start: &DesignResult) -> Result<Point, DesignError> {
        let n = self.n;
        let dt = self.cfg.experiment.sample_interval_s;
        let mut x: Vec<f64> = (0..4 * n)
            .map(|i| {
                let s = &start.stages[i % n].stage;
                [s.duration, s.fore_cmd, s.aft_cmd, s.rate][i / n]
            })
            .collect();
        let (search_cost, evaluations) = (start.search_cost, start.evaluations);
        // The start's total on the sample grid (the search's stage times usually are).
        let m0 = ((start.duration / dt).round() as usize).clamp(self.samples.0, self.samples.1);
        self.project(&mut x, m0 as f64 * dt);
        let Some(mut best) = self.eval(&x, search_cost, evaluations)? else {
            // Moving the start onto the sample grid broke a constraint: keep the start as it is.
            return self.eval_as_is(start);
        };
        let mut budget = self.cfg.search.refine_iterations;
        loop {
            let (p, used) = self.inner(best, budget)?;
            best = p;
            budget = budget.saturating_sub(used);
            let m = (best.result.duration / dt).round() as usize;
            let mut moved = None;
            'outer: for step in [8usize, 4, 2, 1] {
                for up in [true, false] {
                    let Some(m2) = (if up { m.checked_add(step) } else { m.checked_sub(step) }) else { continue };
                    if m2 < self.samples.0 || m2 > self.samples.1 {
                        continue;
                    }
                    let total = m2 as f64 * dt;
                    let scale = total / best.result.duration;
                    let mut trial = best.x.clone();
                    for t in &mut trial[..n] {
                        *t *= scale;
                    }
                    self.project(&mut trial, total);
                    if let Some(q) = self.eval(&trial, search_cost, evaluations)?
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

    /// Compass search from `p` at its total duration: every single-variable move (stage times
    /// in opposite pairs, keeping the total) of `h` times the variable's range is evaluated in
    /// parallel, the best improvement accepted and `h` doubled (up to 5e-2); `h` goes down to 1e-4
    /// by quarters when none improves (Kolda, Lewis and Torczon, *Optimization by direct search*, SIAM Review
    /// 45, 2003). It finishes what the gradient steps leave where a bound or |alpha| blocks
    /// them; every accepted move is feasible and lowers the cost.
    fn polish(&self, mut p: Point, sweeps: usize) -> Result<Point, DesignError> {
        let (n, m) = (self.n, 4 * self.n);
        let (search_cost, evaluations) = (p.result.search_cost, p.result.evaluations);
        let mut h = 1e-2;
        for _ in 0..sweeps {
            let mut moves: Vec<Vec<f64>> = Vec::new();
            for sign in [1.0, -1.0] {
                for i in 0..n {
                    for j in 0..n {
                        if i != j {
                            let mut y = p.x.clone();
                            y[i] += sign * h * self.range(i);
                            y[j] -= sign * h * self.range(j);
                            moves.push(y);
                        }
                    }
                }
                for i in n..m {
                    let mut y = p.x.clone();
                    y[i] = (y[i] + sign * h * self.range(i)).clamp(self.lo[i], self.hi[i]);
                    moves.push(y);
                }
            }
            moves.retain(|y| (0..n).all(|k| y[k] >= self.lo[k] - 1e-9 && y[k] <= self.hi[k] + 1e-9) && y != &p.x);
            let tried: Vec<Result<Option<Point>, DesignError>> =
                moves.par_iter().map(|y| self.eval(y, search_cost, evaluations)).collect();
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
                    h = (2.0 * h).min(5e-2);
                }
                None if h > 1e-4 => h *= 0.25,
                None => break,
            }
        }
        Ok(p)
    }

    /// A start evaluated as it is (its objective at the nominal design).
    fn eval_as_is(&self, start: &DesignResult) -> Result<Point, DesignError> {
        let n = self.n;
        let x: Vec<f64> = (0..4 * n)
            .map(|i| {
                let s = &start.stages[i % n].stage;
                [s.duration, s.fore_cmd, s.aft_cmd, s.rate][i / n]
            })
            .collect();
        let cost = match self.objective {
            Objective::Nominal => start.cost,
            Objective::Mean(samples) => {
                let mut sum = 0.0;
                for s in *samples {
                    sum += s.evaluate(self.cfg, &start.schedule, start.duration)?.cost;
                }
                sum / samples.len() as f64
            }
        };
        Ok(Point { x, cost, result: start.clone() })
    }
}

/// Refines every start in parallel and returns the best design (ties: the earlier start) and its
/// objective. The search cost of the result is the best start's nominal cost.
pub(crate) fn refine_all(
    setup: &Setup,
    objective: &Objective<'_>,
    cfg: &DesignConfig,
    starts: Vec<DesignResult>,
) -> Result<(DesignResult, f64), DesignError> {
    let n = starts.first().map_or(0, |s| s.stages.len());
    let problem = Problem::new(setup, objective, cfg, n);
    let search_cost = starts.iter().map(|s| s.cost).fold(f64::INFINITY, f64::min);
    let refined: Vec<Result<Point, DesignError>> = starts.par_iter().map(|s| problem.refine(s)).collect();
    let mut best: Option<Point> = None;
    for r in refined {
        let p = r?;
        if best.as_ref().is_none_or(|b| p.cost < b.cost) {
            best = Some(p);
        }
    }
    let best = best.ok_or_else(|| DesignError::Infeasible { reason: "no start to refine".into() })?;
    // The best start is finished by a compass search.
    let best = problem.polish(best, cfg.search.polish_sweeps)?;
    let mut result = best.result;
    result.search_cost = search_cost;
    Ok((result, best.cost))
}

/// Refines the physical design `stages` (its stage times, commands and rates, and its total
/// duration on the sample grid) for the experiment `obs`: the refinement of `glider design`
/// from a start given by hand. The start must satisfy the constraints.
pub fn refine_stages(
    file: &glider_model::VehicleFile,
    cfg: &DesignConfig,
    obs: &crate::Observation,
    stages: &[StageChoice],
) -> Result<DesignResult, DesignError> {
    cfg.validate(cfg.source_name())?;
    crate::beam::with_threads(cfg, || {
        let setup = Setup::observed(file, cfg, obs)?;
        let (schedule, duration) = schedule_of_stages(stages, setup.capacity)?;
        let e = setup.evaluate(cfg, &schedule, duration)?;
        if !e.constraints_ok {
            return Err(DesignError::Infeasible { reason: "the start of the refinement breaks a constraint".into() });
        }
        let records =
            stages.iter().map(|&stage| StageRecord { stage, decision: None, partial_cost: f64::NAN }).collect();
        let start = DesignResult::new(records, schedule, duration, e, 0);
        Ok(refine_all(&setup, &Objective::Nominal, cfg, vec![start])?.0)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The exact gradient of the physical variables (commands, rates, stage times in opposite
    /// pairs) and of the largest |alpha| agree with central differences.
    #[test]
    fn gradient_matches_central_differences() {
        let file = glider_model::VehicleFile::report();
        let mut cfg = DesignConfig::default();
        cfg.grid.stages = 2;
        (cfg.search.final_rtol, cfg.search.search_rtol) = (1e-11, 1e-11);
        let setup = Setup::new(&file, &cfg).unwrap();
        let obj = Objective::Nominal;
        let p = Problem::new(&setup, &obj, &cfg, 2);
        let x = [55.0, 45.0, 0.6, 0.9, 0.2, 0.5, 0.005, 0.004];
        let (g, a) = p.gradient(&x).unwrap();
        let f = |x: &[f64]| {
            let (s, t) = schedule_of_stages(&p.stages(x), 1.0).unwrap();
            let e = setup.evaluate(&cfg, &s, t).unwrap();
            (e.cost, e.max_abs_alpha_deg.to_radians())
        };
        let mut dirs: Vec<[f64; 8]> = vec![[1.0, -1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]];
        for i in 2..8 {
            let mut d = [0.0; 8];
            d[i] = 1.0;
            dirs.push(d);
        }
        for d in dirs {
            let i = d.iter().rposition(|v| *v != 0.0).unwrap();
            let h = 1e-4 * x[i].abs();
            let xp: Vec<f64> = x.iter().zip(&d).map(|(a, b)| a + h * b).collect();
            let xm: Vec<f64> = x.iter().zip(&d).map(|(a, b)| a - h * b).collect();
            let ((cp, ap), (cm, am)) = (f(&xp), f(&xm));
            let fd = (cp - cm) / (2.0 * h);
            let exact: f64 = g.iter().zip(&d).map(|(a, b)| a * b).sum();
            assert!((exact - fd).abs() <= 1e-4 * exact.abs() + 1e-9, "direction {d:?}: exact {exact} vs fd {fd}");
            let fda = (ap - am) / (2.0 * h);
            let exact_a: f64 = a.iter().zip(&d).map(|(a, b)| a * b).sum();
            assert!((exact_a - fda).abs() <= 1e-3 * exact_a.abs() + 1e-6, "alpha {d:?}: exact {exact_a} vs fd {fda}");
        }
    }
}
