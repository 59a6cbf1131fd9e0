//! The conventional baseline of a design problem, evaluated: checked before the search over
//! the shortest schedule of the search space, and run over the optimal design's duration.
use crate::problem::DesignProblem;
use crate::result::{DesignResult, Evaluation};
use crate::{DesignConfig, DesignError, conventional};
use ballast_actuator::Schedule;

/// The baseline over the shortest schedule of the search space: a baseline that cannot be
/// evaluated is named before the search, not after it.
pub(crate) fn check_baseline(problem: &DesignProblem, cfg: &DesignConfig) -> Result<(), DesignError> {
    let shortest = cfg.grid.stages as f64 * cfg.stage_time_range().0;
    baseline(problem, cfg, shortest).map(|_| ())
}

/// The conventional input over `duration`, evaluated.
pub(crate) fn conventional_for(
    problem: &DesignProblem,
    cfg: &DesignConfig,
    duration: f64,
) -> Result<DesignResult, DesignError> {
    let (conv, e) = baseline(problem, cfg, duration)?;
    Ok(DesignResult::new(Vec::new(), conv, duration, e, 0))
}

/// The conventional baseline over `duration` and its evaluation; any failure is
/// [`DesignError::Baseline`], naming the baseline's keys.
fn baseline(problem: &DesignProblem, cfg: &DesignConfig, duration: f64) -> Result<(Schedule, Evaluation), DesignError> {
    let cv = &cfg.conventional;
    let fail = |reason: String| DesignError::Baseline {
        file: cfg.source_name().to_string(),
        half_periods: cv.half_periods,
        rate_g_per_s: cv.rate_g_per_s,
        duration,
        reason,
    };
    let conv =
        conventional(problem.trim, problem.climb, duration, cv.half_periods, cv.rate_g_per_s * 1e-3, problem.capacity)
            .map_err(|e| fail(e.to_string()))?;
    let e = problem.evaluate(&conv, duration).map_err(|e| fail(e.to_string()))?;
    Ok((conv, e))
}
