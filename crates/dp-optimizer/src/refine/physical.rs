//! The physical problem's refinement problem: every continuous variable of every stage (stage
//! time, fore and aft command, rate) at a total duration on the sample grid, its feasible
//! points and its exact gradients.
use crate::decision::schedule_of_stages;
use crate::fills::DesignFills;
use crate::layout::Layout;
use crate::problem::DesignProblem;
use crate::refine::objective::Objective;
use crate::refine::problem::{Origin, Point, RefineProblem};
use crate::result::{DesignResult, StageRecord};
use crate::{DesignConfig, DesignError};
use num_dual::Dual64;
use rayon::prelude::*;
use sensitivity::{FisherInfo, information_directional};

/// The fixed data of one refinement of the physical problem.
pub(crate) struct PhysicalProblem<'a> {
    problem: &'a DesignProblem,
    objective: &'a Objective<'a>,
    layout: Layout,
    /// The sample interval (s).
    dt: f64,
    /// The range of the total duration in sample intervals.
    samples: (usize, usize),
}

impl<'a> PhysicalProblem<'a> {
    /// The problem of `n` stages within `cfg.bounds`.
    pub(crate) fn new(problem: &'a DesignProblem, objective: &'a Objective<'a>, cfg: &DesignConfig, n: usize) -> Self {
        let b = &cfg.bounds;
        let layout = Layout::physical(n, b, problem.trim, problem.capacity);
        let dt = cfg.experiment.sample_interval_s;
        let longest = problem.constraints.max_duration_s.unwrap_or(f64::INFINITY).min(n as f64 * b.max_stage_s);
        let samples = ((n as f64 * b.min_stage_s / dt - 1e-9).ceil() as usize, (longest / dt + 1e-9).floor() as usize);
        Self { problem, objective, layout, dt, samples }
    }

    /// The sample interval (s).
    pub(crate) fn sample_interval(&self) -> f64 {
        self.dt
    }

    /// The range of the total duration in sample intervals.
    pub(crate) fn samples(&self) -> (usize, usize) {
        self.samples
    }

    /// The largest |alpha| a step may reach (rad): the limit less its margin.
    pub(crate) fn alpha_limit(&self) -> f64 {
        let c = &self.problem.constraints;
        (c.max_abs_alpha_deg - c.alpha_margin_deg).to_radians()
    }

    /// The exact gradient of the objective at `x` and that of the largest |alpha| at the
    /// nominal coefficients (rad): one dual-seeded propagation per variable and problem, in
    /// parallel, summed in a fixed order. It integrates at the search's tolerance (a descent
    /// direction needs no more; every step is accepted on costs at the final tolerance).
    pub(crate) fn gradient(&self, x: &[f64]) -> Result<(Vec<f64>, Vec<f64>), DesignError> {
        // Problem 0 is the nominal one (its alpha is the constraint's); the objective's follow.
        let mut problems: Vec<&DesignProblem> = vec![self.problem];
        if let Objective::Mean(s) = self.objective {
            problems.extend(s.iter());
        }
        let m = self.layout.len();
        let parts: Vec<Result<(f64, f64), DesignError>> = (0..m * problems.len())
            .into_par_iter()
            .map(|job| {
                let (s, i) = (problems[job / m], job % m);
                let seeded: Vec<Dual64> =
                    (0..m).map(|j| if j == i { Dual64::new(x[j], 1.0) } else { Dual64::from(x[j]) }).collect();
                let fills = DesignFills::with_commands(&self.layout.commands(&seeded), s.trim);
                let d = information_directional(&s.search, &s.y0(), &fills)?;
                let fim = FisherInfo::new(s.search.names(), s.search.nominal(), d.info, d.samples);
                Ok((s.cost.derivative(&fim, &d.d_info)?, d.d_max_abs_alpha))
            })
            .collect();
        let (mut g, mut a) = (vec![0.0; m], vec![0.0; m]);
        let objective_problems = if problems.len() == 1 { 1 } else { problems.len() - 1 };
        for (job, p) in parts.into_iter().enumerate() {
            let (dj, da) = p?;
            if job < m {
                a[job] = da;
            }
            if problems.len() == 1 || job >= m {
                g[job % m] += dj / objective_problems as f64;
            }
        }
        Ok((g, a))
    }

    /// A start evaluated as it is (its objective at the nominal design).
    pub(crate) fn eval_as_is(&self, start: &DesignResult) -> Result<Point, DesignError> {
        let stages: Vec<_> = start.stages.iter().map(|s| s.stage).collect();
        let x = self.layout.of_stages(&stages);
        let cost = self.objective.cost(start.cost, &start.schedule, start.duration)?;
        Ok(Point { x, cost, result: start.clone() })
    }
}

impl RefineProblem for PhysicalProblem<'_> {
    fn layout(&self) -> &Layout {
        &self.layout
    }

    fn eval(&self, x: &[f64], origin: Origin) -> Result<Option<Point>, DesignError> {
        let stages = self.layout.to_stages(x);
        let (schedule, duration) = schedule_of_stages(&stages, self.problem.capacity)?;
        let e = self.problem.evaluate(&schedule, duration)?;
        if !e.constraints_ok {
            return Ok(None);
        }
        let cost = self.objective.cost(e.cost, &schedule, duration)?;
        let records = stages.iter().map(|&stage| StageRecord::physical(stage)).collect();
        let mut result = DesignResult::new(records, schedule, duration, e, origin.evaluations);
        result.search_cost = origin.search_cost;
        Ok(Some(Point { x: x.to_vec(), cost, result }))
    }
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
        let problem = DesignProblem::new(&file, &cfg).unwrap();
        let obj = Objective::Nominal;
        let p = PhysicalProblem::new(&problem, &obj, &cfg, 2);
        let x = [55.0, 45.0, 0.6, 0.9, 0.2, 0.5, 0.005, 0.004];
        let (g, a) = p.gradient(&x).unwrap();
        let f = |x: &[f64]| {
            let (s, t) = schedule_of_stages(&p.layout().to_stages(x), 1.0).unwrap();
            let e = problem.evaluate(&s, t).unwrap();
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
