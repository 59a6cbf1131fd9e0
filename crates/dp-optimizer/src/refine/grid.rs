//! Gradient refinement of a report-grid design's continuous variables: stage times (the
//! switching times), amplitudes and rates, with exact gradients and projection onto the bounds.
//!
//! The total duration is held fixed (the samples are at fixed times; a change of duration would
//! add or drop a sample, a jump of the cost), so the stage times move on the plane
//! `sum T_k = T`. Steps are projected steepest descent in variables normalised to their ranges,
//! with backtracking; a step is accepted only if it lowers the cost and keeps every constraint,
//! so the result is never worse than the design it started from.
use crate::decision::{Decision, StageChoice, schedule_of};
use crate::fills::DesignFills;
use crate::layout::Layout;
use crate::problem::DesignProblem;
use crate::refine::problem::{Origin, Point, RefineProblem};
use crate::result::{DesignResult, StageRecord};
use crate::{DesignConfig, DesignError, Grid};
use ballast_actuator::generators::Direction;
use num_dual::Dual64;
use rayon::prelude::*;
use sensitivity::{FisherInfo, information_directional};

/// The refinement problem of a report-grid design: its decisions' stage times, amplitudes and
/// rates at their directions.
pub(crate) struct GridProblem<'a> {
    problem: &'a DesignProblem,
    base: Vec<Decision>,
    dirs: Vec<(Direction, Direction)>,
    layout: Layout,
}

impl<'a> GridProblem<'a> {
    /// The problem of the decisions `base` within `grid`.
    pub(crate) fn new(problem: &'a DesignProblem, grid: &Grid, base: &[Decision]) -> Self {
        let layout = Layout::report_grid(grid, base, problem.trim, problem.capacity);
        let dirs = base.iter().map(|d| (d.fore, d.aft)).collect();
        Self { problem, base: base.to_vec(), dirs, layout }
    }

    /// The exact gradient dJ/dx of the cost with respect to (durations, amplitudes, rates), one
    /// dual-seeded propagation per variable (in parallel; the order of the result is fixed), the
    /// criterion's derivative taken at the information `fim`.
    pub(crate) fn gradient(&self, x: &[f64], fim: &FisherInfo) -> Result<Vec<f64>, DesignError> {
        let s = self.problem;
        let y0 = s.y0();
        (0..self.layout.len())
            .into_par_iter()
            .map(|i| {
                let seeded: Vec<Dual64> = x
                    .iter()
                    .enumerate()
                    .map(|(j, &v)| if j == i { Dual64::new(v, 1.0) } else { Dual64::from(v) })
                    .collect();
                let fills = DesignFills::new(&self.layout.pulses(&seeded), &self.dirs, s.trim);
                let d = information_directional(&s.exact, &y0, &fills)?;
                Ok(s.cost.derivative(fim, &d.d_info)?)
            })
            .collect()
    }
}

impl RefineProblem for GridProblem<'_> {
    fn layout(&self) -> &Layout {
        &self.layout
    }

    fn eval(&self, x: &[f64], origin: Origin) -> Result<Option<Point>, DesignError> {
        let s = self.problem;
        let dec = self.layout.to_decisions(x, &self.base);
        let (schedule, duration) = schedule_of(&dec, s.trim, s.capacity)?;
        let e = s.evaluate(&schedule, duration)?;
        if !e.constraints_ok {
            return Ok(None);
        }
        let stages = dec
            .iter()
            .map(|&decision| StageRecord {
                stage: StageChoice::of(&decision, s.trim),
                decision: Some(decision),
                partial_cost: f64::NAN,
            })
            .collect();
        let cost = e.cost;
        let mut r = DesignResult::new(stages, schedule, duration, e, origin.evaluations);
        r.search_cost = origin.search_cost;
        Ok(Some(Point { x: x.to_vec(), cost, result: r }))
    }
}

/// Projected steepest descent in variables normalised to their ranges, with backtracking, and
/// its settings.
#[derive(Debug, Clone, Copy)]
pub(crate) struct GridDescent {
    /// The most gradients.
    pub iterations: usize,
    /// The first step, as a fraction of the ranges.
    pub first_step: f64,
    /// The most trials of one iteration (each after the step is scaled by `backtrack`).
    pub backtracks: usize,
    /// The factor of the step after a rejected trial.
    pub backtrack: f64,
    /// The factor of the step after an accepted one (it starts the next iteration).
    pub growth: f64,
    /// The largest step after an accepted one.
    pub largest_step: f64,
    /// The fraction of the cost a trial must gain to be accepted.
    pub min_gain: f64,
}

impl GridDescent {
    /// The descent of at most `iterations` gradients: first step 1/4, halved after a rejected
    /// trial (at most 8 trials), grown by 1.5 after an accepted one (at most 1/2); a trial must
    /// lower the cost by 1e-9 of it.
    pub(crate) fn new(iterations: usize) -> Self {
        Self {
            iterations,
            first_step: 0.25,
            backtracks: 8,
            backtrack: 0.5,
            growth: 1.5,
            largest_step: 0.5,
            min_gain: 1e-9,
        }
    }

    /// Descends from `best` at its total duration; returns the best point.
    pub(crate) fn run(&self, problem: &GridProblem<'_>, mut best: Point) -> Result<Point, DesignError> {
        let layout = problem.layout();
        let m = layout.len();
        let total = best.result.duration;
        let origin = Origin::of(&best.result);
        let mut step = self.first_step;
        for _ in 0..self.iterations {
            let g = problem.gradient(&best.x, &best.result.fim)?;
            // Steepest descent in variables normalised to their ranges.
            let scaled: Vec<f64> = (0..m)
                .map(|i| {
                    let (lo, hi) = layout.bounds(i);
                    g[i] * (hi - lo)
                })
                .collect();
            let norm = scaled.iter().map(|v| v * v).sum::<f64>().sqrt();
            if !(norm > 0.0 && norm.is_finite()) {
                break;
            }
            let mut improved = false;
            for _ in 0..self.backtracks {
                let mut trial: Vec<f64> = (0..m)
                    .map(|i| {
                        let (lo, hi) = layout.bounds(i);
                        (best.x[i] - step * (hi - lo) * scaled[i] / norm).clamp(lo, hi)
                    })
                    .collect();
                layout.project_stage_times(&mut trial, total);
                if let Some(q) = problem.eval(&trial, origin)?
                    && q.cost < best.cost * (1.0 - self.min_gain)
                {
                    best = q;
                    improved = true;
                    step = (step * self.growth).min(self.largest_step);
                    break;
                }
                step *= self.backtrack;
            }
            if !improved {
                break;
            }
        }
        Ok(best)
    }
}

/// Refines `start` (a report-grid design of the search) and returns the better of the two.
pub(crate) fn refine(
    problem: &DesignProblem,
    cfg: &DesignConfig,
    start: DesignResult,
) -> Result<DesignResult, DesignError> {
    let Some(base) = start.stages.iter().map(|s| s.decision).collect::<Option<Vec<Decision>>>() else {
        return Ok(start);
    };
    let grid = GridProblem::new(problem, &cfg.grid, &base);
    let x = grid.layout().of_decisions(&base);
    let start = Point { x, cost: start.cost, result: start };
    Ok(GridDescent::new(cfg.search.refine_iterations).run(&grid, start)?.result)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Space;
    use crate::fills::tests::dirs;
    use crate::layout::{StageBounds, project_durations};

    /// A report-grid design problem of `stages` stages with rates of 3 to 6 g/s.
    fn report_grid(stages: usize, durations_s: &[f64], amplitudes_kg: &[f64]) -> DesignConfig {
        let mut cfg = DesignConfig::default();
        cfg.search.space = Space::ReportGrid.into();
        cfg.grid.stages = stages;
        cfg.grid.durations_s = durations_s.to_vec();
        cfg.grid.amplitudes_kg = amplitudes_kg.to_vec();
        cfg.grid.rates_g_per_s = vec![3.0, 6.0];
        cfg
    }

    /// A report-grid start as the search returns it: evaluated at the final tolerance, its
    /// stages' partial costs marked 1, 2, ... (the refinement cannot compute them, so a
    /// returned design that kept them is the start itself).
    fn start_of(setup: &DesignProblem, dec: &[Decision]) -> DesignResult {
        let (schedule, total) = schedule_of(dec, setup.trim, setup.capacity).unwrap();
        let e = setup.evaluate(&schedule, total).unwrap();
        assert!(e.constraints_ok);
        let stages = dec
            .iter()
            .enumerate()
            .map(|(k, &d)| StageRecord {
                stage: StageChoice::of(&d, setup.trim),
                decision: Some(d),
                partial_cost: (k + 1) as f64,
            })
            .collect();
        DesignResult::new(stages, schedule, total, e, 0)
    }

    /// The variables `(durations, amplitudes, rates)` of a design.
    fn variables_of(r: &DesignResult) -> Vec<f64> {
        let dec: Vec<Decision> = r.stages.iter().map(|s| s.decision.unwrap()).collect();
        let pick = |f: fn(&Decision) -> f64| dec.iter().map(f).collect::<Vec<f64>>();
        [pick(|d| d.duration), pick(|d| d.amplitude), pick(|d| d.rate)].concat()
    }

    /// The refinement's iterates are those of the rule its documentation states, restated
    /// here in variables normalised to their boxes: from the design's variables x with box
    /// [lo, hi] (width w = hi - lo), the gradient of the cost in the normalised variables is
    /// w g; a trial moves x by -s w (w g) / |w g|, is clamped to the box and its stage times
    /// projected onto their total; the first step tried is s = 1/4, a trial that does not
    /// lower the cost by 1e-9 of it (or breaks a constraint) halves s (at most 8 trials), and
    /// after an accepted trial the next iteration starts from 1.5 s (at most 1/2). Three
    /// stages from the middle of a wide box, with unequal stage times that stay inside it.
    #[test]
    fn refinement_steps_are_normalised_steepest_descent_with_backtracking() {
        let file = glider_model::VehicleFile::report();
        let cfg = report_grid(3, &[40.0, 60.0], &[0.03, 0.1]);
        let setup = DesignProblem::new(&file, &cfg).unwrap();
        let dec: Vec<Decision> = dirs()
            .into_iter()
            .zip([(45.0, 0.05, 0.004), (55.0, 0.08, 0.005), (50.0, 0.05, 0.0045)])
            .map(|((fore, aft), (duration, amplitude, rate))| Decision { rate, amplitude, duration, fore, aft })
            .collect();
        let start = start_of(&setup, &dec);
        let grid = GridProblem::new(&setup, &cfg.grid, &dec);
        let boxes: Vec<(f64, f64)> = (0..9)
            .map(|i| {
                let b = StageBounds::of(&cfg.grid, &dec[i % 3], setup.trim, setup.capacity);
                [b.dur, b.amp, b.rate][i / 3]
            })
            .collect();
        assert!(boxes.iter().all(|(lo, hi)| hi > lo), "{boxes:?}");
        let evaluate = |x: &[f64]| {
            let (s, t) = schedule_of(&grid.layout().to_decisions(x, &dec), setup.trim, setup.capacity).unwrap();
            setup.evaluate(&s, t).unwrap()
        };
        let (mut x, mut s, mut cost, mut fim) = (variables_of(&start), 0.25, start.cost, start.fim.clone());
        let mut first_trials_taken = 0;
        for iterations in 1..=3 {
            // The rule's next iterate.
            let g = grid.gradient(&x, &fim).unwrap();
            let wg: Vec<f64> = g.iter().zip(&boxes).map(|(g, (lo, hi))| (hi - lo) * g).collect();
            let length = wg.iter().map(|v| v * v).sum::<f64>().sqrt();
            let mut accepted = None;
            for trial in 0..8 {
                let mut xt: Vec<f64> = (0..9)
                    .map(|i| {
                        let (lo, hi) = boxes[i];
                        (x[i] - s * (hi - lo) * wg[i] / length).clamp(lo, hi)
                    })
                    .collect();
                project_durations(&mut xt[..3], &boxes[..3], start.duration);
                let e = evaluate(&xt);
                if e.constraints_ok && e.cost < cost * (1.0 - 1e-9) {
                    first_trials_taken += usize::from(trial == 0);
                    accepted = Some((xt, e));
                    break;
                }
                s *= 0.5;
            }
            let (xt, e) = accepted.expect("a descent step lowers the cost");
            (x, cost, fim, s) = (xt, e.cost, e.fim, (1.5 * s).min(0.5));
            // The refinement's.
            let limited = DesignConfig {
                search: crate::config::SearchConfig { refine_iterations: iterations, ..cfg.search.clone() },
                ..cfg.clone()
            };
            let r = refine(&setup, &limited, start.clone()).unwrap();
            let got = variables_of(&r);
            for (i, (a, b)) in got.iter().zip(&x).enumerate() {
                let w = boxes[i].1 - boxes[i].0;
                assert!((a - b).abs() <= 1e-9 * w, "iteration {iterations}, variable {i}: {a} vs the rule's {b}");
            }
            assert!((r.cost - cost).abs() <= 1e-9 * cost, "{} vs {cost}", r.cost);
            assert!(r.stages.iter().all(|s| s.partial_cost.is_nan()), "a refined design has no partial costs");
        }
        // The test exercises the rule: the cost fell, some iteration took its first trial
        // (then the next starts from a longer step), and the stage times moved apart inside
        // their box.
        assert!(cost < start.cost * (1.0 - 1e-3), "{cost} vs {}", start.cost);
        assert!(first_trials_taken >= 1, "no iteration accepted its first trial");
        let d = &x[..3];
        assert!(d.iter().all(|t| *t > 40.0 && *t < 60.0) && (d[0] - d[1]).abs() > 1.0, "stage times {d:?}");
    }

    /// A design that no feasible step improves comes back as it came: here one stage whose
    /// only free variable, the rate, sits at the end of its range the gradient pushes it
    /// beyond, so every trial is the design itself (clamped), of exactly its cost.
    #[test]
    fn a_design_no_step_improves_is_returned_as_it_came() {
        let file = glider_model::VehicleFile::report();
        let mut cfg = report_grid(1, &[60.0], &[0.2]);
        cfg.search.refine_iterations = 5;
        let setup = DesignProblem::new(&file, &cfg).unwrap();
        let dir = [(Direction::Absorb, Direction::Absorb)];
        let mut pushed_out = 0;
        for rate in [3e-3, 6e-3] {
            let dec = [Decision { rate, amplitude: 0.2, duration: 60.0, fore: dir[0].0, aft: dir[0].1 }];
            let start = start_of(&setup, &dec);
            let g = GridProblem::new(&setup, &cfg.grid, &dec).gradient(&variables_of(&start), &start.fim).unwrap();
            // Descent moves the rate by -g: out of its range at 3 g/s if g > 0, at 6 g/s if g < 0.
            if (rate == 3e-3) != (g[2] < 0.0) {
                pushed_out += 1;
                let r = refine(&setup, &cfg, start.clone()).unwrap();
                assert_eq!(r.cost, start.cost);
                assert_eq!(r.stages, start.stages, "rate {rate}");
            }
        }
        assert!(pushed_out >= 1, "the gradient points into the range at both ends");
    }

    /// The exact gradient agrees with central differences of the cost.
    #[test]
    fn gradient_matches_finite_differences() {
        let file = glider_model::VehicleFile::report();
        let mut cfg = DesignConfig::default();
        cfg.search.final_rtol = 1e-11;
        let setup = DesignProblem::new(&file, &cfg).unwrap();
        let x = [40.0, 55.0, 47.0, 0.2, 0.15, 0.1, 0.004, 0.006, 0.003];
        let base: Vec<Decision> = dirs()
            .into_iter()
            .map(|(fore, aft)| Decision { rate: 0.0, amplitude: 0.0, duration: 0.0, fore, aft })
            .collect();
        let grid = GridProblem::new(&setup, &cfg.grid, &base);
        let cost = |x: &[f64]| {
            let (s, t) = schedule_of(&grid.layout().to_decisions(x, &base), setup.trim, setup.capacity).unwrap();
            let e = setup.evaluate(&s, t).unwrap();
            (e.fim, e.cost)
        };
        let (fim, _) = cost(&x);
        let g = grid.gradient(&x, &fim).unwrap();
        // Directions: stage times moved on the plane of fixed total duration (as the
        // refinement moves them: a change of the total would add or drop a sample), an
        // amplitude, two rates.
        let mut dirs_x: Vec<[f64; 9]> = Vec::new();
        for (i, j) in [(0usize, 2usize), (1, 0)] {
            let mut d = [0.0; 9];
            d[i] = 1.0;
            d[j] = -1.0;
            dirs_x.push(d);
        }
        for i in [4usize, 7, 8] {
            let mut d = [0.0; 9];
            d[i] = 1.0;
            dirs_x.push(d);
        }
        for d in dirs_x {
            let h = d
                .iter()
                .zip(&x)
                .map(|(di, xi)| if *di != 0.0 { 1e-4 * xi.abs() } else { f64::INFINITY })
                .fold(f64::INFINITY, f64::min);
            let xp: Vec<f64> = x.iter().zip(&d).map(|(xi, di)| xi + h * di).collect();
            let xm: Vec<f64> = x.iter().zip(&d).map(|(xi, di)| xi - h * di).collect();
            let fd = (cost(&xp).1 - cost(&xm).1) / (2.0 * h);
            let exact: f64 = g.iter().zip(&d).map(|(gi, di)| gi * di).sum();
            // Costs integrated at rtol 1e-11 (noise ~1e-10 of the cost, divided by the relative
            // step 1e-4: ~1e-6). The cost is C1 but only piecewise C2 in the rates and stage
            // times (an engine's arrival kink moves with them), which limits the central
            // difference's truncation error to ~h |J''| jumps: 1e-4 relative observed at worst
            // 2e-5.
            assert!(
                (exact - fd).abs() <= 1e-4 * exact.abs() + 1e-9,
                "direction {d:?}: exact {exact} vs finite difference {fd}"
            );
        }
    }
}
