//! The top-level design: the problem set up, the baseline checked, the search, the refinement
//! of its finalists and the baseline over the optimal design's duration; and the evaluation or
//! refinement of a schedule given by hand.
use crate::baseline::{check_baseline, conventional_for};
use crate::decision::{StageChoice, schedule_of_stages};
use crate::problem::DesignProblem;
use crate::refine::{Objective, refine_all, refine_grid};
use crate::result::{DesignResult, Evaluation, StageRecord};
use crate::search::finalists;
use crate::threads::with_threads;
use crate::{DesignConfig, DesignError, Observation, Space};
use ballast_actuator::Schedule;
use glider_model::VehicleFile;

/// Designs the optimal input and evaluates the conventional baseline over the same duration.
/// `progress(done, total)` is called as candidates are evaluated (from worker threads).
pub fn design(
    file: &VehicleFile,
    cfg: &DesignConfig,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<(DesignResult, DesignResult), DesignError> {
    design_observed(file, cfg, &Observation::default(), progress)
}

/// [`design`] for an experiment that observes and estimates what `obs` says.
pub fn design_observed(
    file: &VehicleFile,
    cfg: &DesignConfig,
    obs: &Observation,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<(DesignResult, DesignResult), DesignError> {
    cfg.validate(cfg.source_name())?;
    with_threads(cfg, || {
        let problem = DesignProblem::observed(file, cfg, obs)?;
        check_baseline(&problem, cfg)?;
        let clock = std::time::Instant::now();
        let mut feasible = finalists(&problem, cfg, progress)?;
        let t_search = clock.elapsed().as_secs_f64();
        let mut optimal = match cfg.space() {
            Space::ReportGrid => {
                let best = feasible.swap_remove(0);
                if cfg.search.refine { refine_grid(&problem, cfg, best)? } else { best }
            }
            Space::Physical => {
                feasible.truncate(cfg.search.starts);
                if cfg.search.refine {
                    refine_all(&problem, &Objective::Nominal, cfg, feasible)?.0
                } else {
                    feasible.swap_remove(0)
                }
            }
        };
        optimal.timings = (t_search, clock.elapsed().as_secs_f64() - t_search);
        let conventional = conventional_for(&problem, cfg, optimal.duration)?;
        Ok((optimal, conventional))
    })
}

/// Evaluates any schedule for a vehicle and configuration at the final tolerance.
pub fn evaluate_schedule(
    file: &VehicleFile,
    cfg: &DesignConfig,
    schedule: &Schedule,
    duration: f64,
) -> Result<Evaluation, DesignError> {
    evaluate_schedule_observed(file, cfg, &Observation::default(), schedule, duration)
}

/// [`evaluate_schedule`] for an experiment that observes and estimates what `obs` says.
pub fn evaluate_schedule_observed(
    file: &VehicleFile,
    cfg: &DesignConfig,
    obs: &Observation,
    schedule: &Schedule,
    duration: f64,
) -> Result<Evaluation, DesignError> {
    DesignProblem::observed(file, cfg, obs)?.evaluate(schedule, duration)
}

/// Refines the physical design `stages` (its stage times, commands and rates, and its total
/// duration on the sample grid) for the experiment `obs`: the refinement of `glider design`
/// from a start given by hand. The start must satisfy the constraints.
pub fn refine_stages(
    file: &VehicleFile,
    cfg: &DesignConfig,
    obs: &Observation,
    stages: &[StageChoice],
) -> Result<DesignResult, DesignError> {
    cfg.validate(cfg.source_name())?;
    with_threads(cfg, || {
        let problem = DesignProblem::observed(file, cfg, obs)?;
        let (schedule, duration) = schedule_of_stages(stages, problem.capacity)?;
        let e = problem.evaluate(&schedule, duration)?;
        if !e.constraints_ok {
            return Err(DesignError::Infeasible { reason: "the start of the refinement breaks a constraint".into() });
        }
        let records = stages.iter().map(|&stage| StageRecord::physical(stage)).collect();
        let start = DesignResult::new(records, schedule, duration, e, 0);
        Ok(refine_all(&problem, &Objective::Nominal, cfg, vec![start])?.0)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::conventional;

    /// A glide angle shallower than the vehicle's best glide names the configuration file, the
    /// key, the value and the range (which the vehicle's coefficients set).
    #[test]
    fn too_shallow_a_glide_angle_names_the_file_and_the_key() {
        let cfg = DesignConfig::from_toml_str("[experiment]\nglide_angle_deg = -3.0\n", "d.toml").unwrap();
        let e = design(&VehicleFile::report(), &cfg, &|_, _| {}).unwrap_err();
        let text = e.to_string();
        assert!(
            text.starts_with(
                "d.toml: experiment.glide_angle_deg = -3: too shallow for the hydrodynamics of <report glider>"
            ) && text.contains("the initial steady glide needs 6.3148 <= |glide_angle_deg| < 90 deg (descending)"),
            "{text}"
        );
        // A configuration built in code says so.
        let mut cfg = DesignConfig::default();
        cfg.experiment.glide_angle_deg = 5.0;
        let text = evaluate_schedule(
            &VehicleFile::report(),
            &cfg,
            &conventional((0.5, 0.5), (0.5, 0.5), 100.0, 1, 0.004, 1.0).unwrap(),
            100.0,
        )
        .err()
        .map(|e| e.to_string())
        .unwrap_or_default();
        assert!(text.starts_with("<config>: experiment.glide_angle_deg = 5: too shallow"), "{text}");
    }
}
