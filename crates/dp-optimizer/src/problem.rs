//! The design problem: the vehicle and its initial glide, the experiments at the search's and
//! the final tolerance, the criterion and the constraints, fixed during a design; and the
//! evaluation of a schedule against them.
use crate::decision::{Decision, StageChoice, schedule_of, schedule_of_stages};
use crate::result::{Evaluation, StageRecord};
use crate::{Constraints, Criterion, DesignConfig, DesignError, Observation};
use ballast_actuator::Schedule;
use glider_model::VehicleFile;
use glider_model::integrate::Dop853;
use glider_model::steady::{steady_glide, twin_fills};
use glider_model::{GlideSpec, ModelError, SteadyGlide};
use nalgebra::{DMatrix, SVector};
use sensitivity::{
    Checkpoint, DesignCriterion, Experiment, ExperimentSpec, FisherInfo, InitialCondition, InitialState, NoiseModel,
    Parameter,
};

/// Everything fixed during a design: vehicle, initial glide, experiments at both tolerances,
/// the criterion and the constraints.
pub(crate) struct DesignProblem {
    /// The initial steady glide.
    pub glide: SteadyGlide,
    /// The fills that trim it (the reference of every command).
    pub trim: (f64, f64),
    /// The fills that trim its mirror, the climb of the conventional baseline.
    pub climb: (f64, f64),
    /// The engines' capacity (kg).
    pub capacity: f64,
    /// The experiment integrated at the search's tolerance.
    pub search: Experiment,
    /// The experiment integrated at the final tolerance.
    pub exact: Experiment,
    /// The criterion.
    pub criterion: Criterion,
    /// Its cost function.
    pub cost: Box<dyn DesignCriterion>,
    /// The weak prior information that ranks partial designs.
    pub prior: DMatrix<f64>,
    /// Depth at t = 0 (m).
    pub depth0: f64,
    /// The constraints every returned design satisfies.
    pub constraints: Constraints,
}

impl DesignProblem {
    /// The problem of `cfg` for the default observation.
    #[cfg(test)]
    pub(crate) fn new(file: &VehicleFile, cfg: &DesignConfig) -> Result<Self, DesignError> {
        Self::observed(file, cfg, &Observation::default())
    }

    /// The problem of `cfg` for an experiment that observes and estimates what `obs` says.
    pub(crate) fn observed(file: &VehicleFile, cfg: &DesignConfig, obs: &Observation) -> Result<Self, DesignError> {
        let e = &cfg.experiment;
        let engines = file.require_engines()?;
        let xi = e.glide_angle_deg.to_radians();
        // A glide angle the vehicle cannot fly is an error of the configuration's key.
        let angle_error = |err: ModelError, what: &str| match err {
            ModelError::GlideTooShallow { min_deg, direction, .. } => DesignError::Invalid {
                file: cfg.source_name().into(),
                field: "experiment.glide_angle_deg".into(),
                value: e.glide_angle_deg.to_string(),
                reason: format!(
                    "too shallow for the hydrodynamics of {}: {what} needs {min_deg:.4} <= |glide_angle_deg| < 90 deg ({direction})",
                    file.source
                ),
            },
            other => other.into(),
        };
        let glide = steady_glide(&file.vehicle, &file.hydrodynamics, xi, GlideSpec::Speed(e.speed))
            .map_err(|err| angle_error(err, "the initial steady glide"))?;
        let trim = twin_fills(&file.vehicle, &engines, &glide)?;
        let mirror = steady_glide(&file.vehicle, &file.hydrodynamics, -xi, GlideSpec::Speed(e.speed))
            .map_err(|err| angle_error(err, "the mirrored glide of the conventional baseline"))?;
        let climb = twin_fills(&file.vehicle, &engines, &mirror)?;
        // The design's experiment: the observation's sensors and parameters, the
        // configuration's sampling, and its start. A trim start of the design is known by its
        // glide angle and speed (those of the configuration): the fills that hold it follow the
        // coefficients, as in `glider fisher --initial-state trim` without --initial-fills.
        let mut y0 = glide.twin_state();
        y0[1] = obs.initial_depth.unwrap_or(0.0);
        let spec = ExperimentSpec {
            sensors: match &obs.sensors {
                Some(s) => s.clone(),
                None => NoiseModel::new(e.noise)?.into(),
            },
            parameters: obs.parameters.clone().unwrap_or_else(|| Parameter::SIX.to_vec()),
            sample_interval: Some(e.sample_interval_s),
            initial_depth: obs.initial_depth,
            initial: match obs.initial {
                InitialState::Known => InitialCondition::Known { y0, fills: trim },
                InitialState::Trim => InitialCondition::TrimAtGlide { xi, speed: e.speed },
                InitialState::Estimate => InitialCondition::Estimate { y0, fills: trim },
            },
        };
        let base = Experiment::from_file(file)?
            .with_spec(&spec)?
            .with_monitor_interval(Some(cfg.constraints.monitor_interval_s))?;
        let search = base.clone().with_integrator(Dop853::new(cfg.search.search_rtol, cfg.search.search_rtol * 0.1)?);
        let exact = base.with_integrator(Dop853::new(cfg.search.final_rtol, cfg.search.final_rtol * 0.1)?);
        let criterion = Criterion::of(&cfg.search.criterion)?;
        // Weak prior for ranking partial designs: prior sd of 100 s_i per parameter.
        let nominal = search.nominal();
        let prior = DMatrix::from_fn(nominal.len(), nominal.len(), |i, j| {
            if i == j { 1.0 / (100.0 * nominal[i].abs().max(1.0)).powi(2) } else { 0.0 }
        });
        let depth0 = obs.initial_depth.unwrap_or(0.0);
        Ok(Self {
            glide,
            trim,
            climb,
            capacity: engines.capacity,
            search,
            exact,
            criterion,
            cost: criterion.cost_function(),
            prior,
            depth0,
            constraints: cfg.constraints.clone(),
        })
    }

    /// The state at t = 0: the initial steady glide at the initial depth.
    pub(crate) fn y0(&self) -> SVector<f64, 6> {
        let mut y = self.glide.twin_state();
        y[1] = self.depth0;
        y
    }

    /// The ranking cost of a partial design (information plus the weak prior).
    pub(crate) fn partial_cost(&self, cp: &Checkpoint) -> f64 {
        let f = FisherInfo::new(self.search.names(), self.search.nominal(), &cp.info + &self.prior, cp.samples);
        self.cost.cost(&f).unwrap_or(f64::INFINITY)
    }

    /// Whether a run of largest |alpha| `max_alpha` (rad) and depth range `depth` (m) keeps
    /// the |alpha| limit (with its margin) and the depth window.
    pub(crate) fn feasible(&self, max_alpha: f64, depth: (f64, f64)) -> bool {
        let c = &self.constraints;
        max_alpha.to_degrees() < c.max_abs_alpha_deg - c.alpha_margin_deg
            && c.min_depth_m.is_none_or(|d| depth.0 >= d)
            && c.max_depth_m.is_none_or(|d| depth.1 <= d)
    }

    /// Evaluates a whole schedule at the final tolerance.
    pub(crate) fn evaluate(&self, schedule: &Schedule, duration: f64) -> Result<Evaluation, DesignError> {
        self.exact.check_samples(duration)?;
        let cp = self.exact.advance(&self.exact.start(&self.y0(), self.trim)?, schedule.stages(), duration)?;
        let fim = FisherInfo::new(self.exact.names(), self.exact.nominal(), cp.info, cp.samples);
        let cost = self.cost.cost(&fim)?;
        if !cost.is_finite() {
            return Err(DesignError::Infeasible {
                reason: format!(
                    "the {} cost of a {duration} s schedule is {cost}: the information or its inverse leaves the range of a double (check experiment.noise)",
                    self.criterion
                ),
            });
        }
        let constraints_ok = self.feasible(cp.max_abs_alpha, cp.depth_range)
            && self.constraints.max_duration_s.is_none_or(|d| duration <= d + 1e-9);
        Ok(Evaluation {
            fim,
            cost,
            max_abs_alpha_deg: cp.max_abs_alpha.to_degrees(),
            depth_range: cp.depth_range,
            constraints_ok,
        })
    }

    /// The schedule of a design's stage records (the report grid's pulses, or the physical
    /// stages) and its duration (s).
    pub(crate) fn schedule_of_records(&self, stages: &[StageRecord]) -> Result<(Schedule, f64), DesignError> {
        let decisions: Option<Vec<Decision>> = stages.iter().map(|s| s.decision).collect();
        Ok(match decisions {
            Some(d) => schedule_of(&d, self.trim, self.capacity)?,
            None => {
                let c: Vec<StageChoice> = stages.iter().map(|s| s.stage).collect();
                schedule_of_stages(&c, self.capacity)?
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::conventional;

    /// A schedule shorter than the sample interval is evaluated as an error naming both.
    #[test]
    fn a_schedule_without_samples_is_named() {
        let mut cfg = DesignConfig::default();
        cfg.experiment.sample_interval_s = 5.0;
        let file = VehicleFile::report();
        let problem = DesignProblem::new(&file, &cfg).unwrap();
        let s = conventional(problem.trim, problem.climb, 4.0, 1, 0.004, 1.0).unwrap();
        let e = problem.evaluate(&s, 4.0).unwrap_err();
        assert_eq!(
            e,
            DesignError::Sensitivity(sensitivity::SensitivityError::NoSamples { sample_interval: 5.0, duration: 4.0 })
        );
    }
}
