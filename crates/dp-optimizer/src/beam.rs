//! The stage-wise search (dynamic programming with a beam) and the evaluation of schedules.
use crate::decision::{Decision, StageChoice, legal_decisions, physical_decisions, schedule_of, schedule_of_stages};
use crate::{Criterion, DesignConfig, DesignError, Space, conventional, multistart, refine};
use ballast_actuator::{Schedule, Stage};
use glider_model::Parameter;
use glider_model::VehicleFile;
use glider_model::integrate::Dop853;
use glider_model::steady::{steady_glide, twin_fills};
use glider_model::{GlideSpec, ModelError, SteadyGlide};
use nalgebra::{DMatrix, SVector};
use rayon::prelude::*;
use sensitivity::{Checkpoint, DesignCriterion, Experiment, FisherInfo, InitialState, NoiseModel, Sensors};

/// One stage of a result with the cost of the partial design ending there.
#[derive(Debug, Clone, PartialEq)]
pub struct StageRecord {
    /// The stage: commands, rate, stage time.
    pub stage: StageChoice,
    /// Its report-grid form (amplitude and directions) when the search space is the report's
    /// grid; `None` in the physical space.
    pub decision: Option<Decision>,
    /// Criterion of the information up to the end of this stage (with the weak prior).
    pub partial_cost: f64,
}

/// A designed (or baseline) input and its evaluation at the final tolerance.
#[derive(Debug, Clone)]
pub struct DesignResult {
    /// The stages (empty for the conventional input, which is not a pulse design).
    pub stages: Vec<StageRecord>,
    /// The schedule.
    pub schedule: Schedule,
    /// Total duration (s).
    pub duration: f64,
    /// The criterion of its information.
    pub cost: f64,
    /// Its information.
    pub fim: FisherInfo,
    /// Largest |alpha| over the run (deg) (samples and monitoring grid).
    pub max_abs_alpha_deg: f64,
    /// Depth range over the run (m).
    pub depth_range: (f64, f64),
    /// Whether every constraint holds.
    pub constraints_ok: bool,
    /// Cost of the design the search found, before refinement.
    pub search_cost: f64,
    /// Partial designs evaluated.
    pub evaluations: usize,
    /// Wall time of the search and of the refinement (s).
    pub timings: (f64, f64),
}

/// A schedule evaluated at the final tolerance.
#[derive(Debug, Clone)]
pub struct Evaluation {
    /// Its information.
    pub fim: FisherInfo,
    /// The criterion of the information.
    pub cost: f64,
    /// Largest |alpha| over the run (deg).
    pub max_abs_alpha_deg: f64,
    /// Depth range (m).
    pub depth_range: (f64, f64),
    /// Whether every constraint holds.
    pub constraints_ok: bool,
}

/// The final beam: stage records and ranking cost of each partial design, best first.
type Finalists = Vec<(Vec<StageRecord>, f64)>;

impl DesignResult {
    /// A result from its evaluation (the search cost is the evaluated cost).
    pub fn new(stages: Vec<StageRecord>, schedule: Schedule, duration: f64, e: Evaluation, evaluations: usize) -> Self {
        Self {
            stages,
            schedule,
            duration,
            cost: e.cost,
            fim: e.fim,
            max_abs_alpha_deg: e.max_abs_alpha_deg,
            depth_range: e.depth_range,
            constraints_ok: e.constraints_ok,
            search_cost: e.cost,
            evaluations,
            timings: (0.0, 0.0),
        }
    }
}

/// What the designed experiment observes and estimates: the sensors (default: the
/// configuration's noise on `omega2, v1, v3`), how its initial state is defined and which
/// parameters are estimated (default: the six K's).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Observation {
    /// The sampled outputs and their noise; `None`: `omega2, v1, v3` with `experiment.noise`.
    pub sensors: Option<Sensors>,
    /// How the state at t = 0 is defined (the fills at t = 0 are the design's trim fills; a
    /// trim start is known by the configuration's glide angle and speed, and the fills that
    /// hold it follow the coefficients).
    pub initial: InitialState,
    /// The depth at t = 0 (m) when it is known; otherwise it is 0 and, when depth is an
    /// output, its offset `depth0` is estimated.
    pub initial_depth: Option<f64>,
    /// The estimated parameters; `None`: the six K's.
    pub parameters: Option<Vec<Parameter>>,
}

/// Everything fixed during a design: vehicle, initial glide, experiments at both tolerances.
pub(crate) struct Setup {
    pub glide: SteadyGlide,
    pub trim: (f64, f64),
    pub climb: (f64, f64),
    pub capacity: f64,
    pub search: Experiment,
    pub exact: Experiment,
    pub criterion: Box<dyn DesignCriterion>,
    pub prior: DMatrix<f64>,
    /// Depth at t = 0 (m).
    pub depth0: f64,
}

impl Setup {
    #[cfg(test)]
    pub(crate) fn new(file: &VehicleFile, cfg: &DesignConfig) -> Result<Self, DesignError> {
        Self::observed(file, cfg, &Observation::default())
    }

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
        let mut base = Experiment::from_file(file)?
            .with_noise(NoiseModel::new(e.noise)?)
            .with_sample_interval(e.sample_interval_s)?
            .with_monitor_interval(Some(cfg.constraints.monitor_interval_s))?
            .with_depth0_known(obs.initial_depth.is_some());
        if let Some(p) = &obs.parameters {
            base = base.with_parameters(p)?;
        }
        if let Some(sensors) = &obs.sensors {
            base = base.with_sensors(sensors.clone())?;
        }
        // A trim start of the design is known by its glide angle and speed (those of the
        // configuration): the fills that hold it follow the coefficients, as in `glider fisher
        // --initial-state trim` without --initial-fills.
        let glide_known = (obs.initial == InitialState::Trim).then_some((xi, e.speed));
        let base = base.with_initial_state(obs.initial)?.with_trim_glide(glide_known)?;
        let search = base.clone().with_integrator(Dop853::new(cfg.search.search_rtol, cfg.search.search_rtol * 0.1)?);
        let exact = base.with_integrator(Dop853::new(cfg.search.final_rtol, cfg.search.final_rtol * 0.1)?);
        let criterion = Criterion::of(&cfg.search.criterion)?.cost_function();
        // Weak prior for ranking partial designs: prior sd of 100 s_i per parameter.
        let nominal = search.nominal();
        let prior = DMatrix::from_fn(nominal.len(), nominal.len(), |i, j| {
            if i == j { 1.0 / (100.0 * nominal[i].abs().max(1.0)).powi(2) } else { 0.0 }
        });
        let depth0 = obs.initial_depth.unwrap_or(0.0);
        Ok(Self { glide, trim, climb, capacity: engines.capacity, search, exact, criterion, prior, depth0 })
    }

    pub(crate) fn y0(&self) -> SVector<f64, 6> {
        let mut y = self.glide.twin_state();
        y[1] = self.depth0;
        y
    }

    /// The ranking cost of a partial design (information plus the weak prior).
    fn partial_cost(&self, cp: &Checkpoint) -> f64 {
        let f = FisherInfo::new(self.search.names(), self.search.nominal(), &cp.info + &self.prior, cp.samples);
        self.criterion.cost(&f).unwrap_or(f64::INFINITY)
    }

    pub(crate) fn feasible(&self, cfg: &DesignConfig, max_alpha: f64, depth: (f64, f64)) -> bool {
        let c = &cfg.constraints;
        max_alpha.to_degrees() < c.max_abs_alpha_deg - c.alpha_margin_deg
            && c.min_depth_m.is_none_or(|d| depth.0 >= d)
            && c.max_depth_m.is_none_or(|d| depth.1 <= d)
    }

    /// Evaluates a whole schedule at the final tolerance.
    pub(crate) fn evaluate(
        &self,
        cfg: &DesignConfig,
        schedule: &Schedule,
        duration: f64,
    ) -> Result<Evaluation, DesignError> {
        self.exact.check_samples(duration)?;
        let cp = self.exact.advance(&self.exact.start(&self.y0(), self.trim)?, schedule.stages(), duration)?;
        let fim = FisherInfo::new(self.exact.names(), self.exact.nominal(), cp.info, cp.samples);
        let cost = self.criterion.cost(&fim)?;
        if !cost.is_finite() {
            return Err(DesignError::Infeasible {
                reason: format!(
                    "the {} cost of a {duration} s schedule is {cost}: the information or its inverse leaves the range of a double (check experiment.noise)",
                    cfg.search.criterion
                ),
            });
        }
        let constraints_ok = self.feasible(cfg, cp.max_abs_alpha, cp.depth_range)
            && cfg.constraints.max_duration_s.is_none_or(|d| duration <= d + 1e-9);
        Ok(Evaluation {
            fim,
            cost,
            max_abs_alpha_deg: cp.max_abs_alpha.to_degrees(),
            depth_range: cp.depth_range,
            constraints_ok,
        })
    }
}

/// A partial design in the beam.
#[derive(Clone)]
struct Node {
    stages: Vec<StageRecord>,
    cp: Checkpoint,
    cost: f64,
}

impl Node {
    fn duration(&self) -> f64 {
        self.cp.t
    }
}

/// Whether two checkpoints are the same point of the search (same fills and state).
fn same_point(a: &Checkpoint, b: &Checkpoint) -> bool {
    (a.fills.0 - b.fills.0).abs() < 1e-12
        && (a.fills.1 - b.fills.1).abs() < 1e-12
        && (a.t - b.t).abs() < 1e-9
        && a.state.iter().zip(&b.state).all(|(x, y)| (x - y).abs() <= 1e-9 * x.abs().max(1.0))
}

/// The stage-wise beam search; returns the final beam, best first, and the evaluation count.
pub(crate) fn search(
    setup: &Setup,
    cfg: &DesignConfig,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<(Finalists, usize), DesignError> {
    let legal: Vec<(StageChoice, Option<Decision>)> = match cfg.space() {
        Space::ReportGrid => legal_decisions(&cfg.grid, setup.trim, setup.capacity)
            .into_iter()
            .map(|d| (StageChoice::of(&d, setup.trim), Some(d)))
            .collect(),
        Space::Physical => physical_decisions(cfg, setup.trim, setup.capacity).into_iter().map(|c| (c, None)).collect(),
    };
    if legal.is_empty() {
        return Err(DesignError::Infeasible {
            reason: format!(
                "every decision of the grid commands a fill outside 0..={} kg from the trim fills ({:.4}, {:.4}) kg",
                setup.capacity, setup.trim.0, setup.trim.1
            ),
        });
    }
    let start = setup.search.start(&setup.y0(), setup.trim)?;
    let mut beam = vec![Node { stages: Vec::new(), cp: start, cost: f64::INFINITY }];
    let stages = cfg.grid.stages;
    let total_work = legal.len() * (1 + (stages - 1) * cfg.search.beam_width);
    let done = std::sync::atomic::AtomicUsize::new(0);
    let mut evaluations = 0;
    for _stage in 0..stages {
        let jobs: Vec<(usize, usize)> = (0..beam.len())
            .flat_map(|p| (0..legal.len()).map(move |d| (p, d)))
            .filter(|&(p, d)| {
                cfg.constraints.max_duration_s.is_none_or(|m| beam[p].duration() + legal[d].0.duration <= m + 1e-9)
            })
            .collect();
        evaluations += jobs.len();
        let results: Vec<Option<Node>> = jobs
            .par_iter()
            .map(|&(p, d)| {
                let parent = &beam[p];
                let (choice, decision) = legal[d];
                let stage = Stage {
                    t_start: parent.cp.t,
                    fore_cmd: choice.fore_cmd,
                    aft_cmd: choice.aft_cmd,
                    max_rate: choice.rate,
                };
                let out =
                    setup.search.advance(&parent.cp, &[stage], parent.cp.t + choice.duration).ok().and_then(|cp| {
                        if !setup.feasible(cfg, cp.max_abs_alpha, cp.depth_range) {
                            return None;
                        }
                        let cost = setup.partial_cost(&cp);
                        let mut stages = parent.stages.clone();
                        stages.push(StageRecord { stage: choice, decision, partial_cost: cost });
                        Some(Node { stages, cp, cost })
                    });
                let n = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
                progress(n.min(total_work), total_work);
                out
            })
            .collect();
        // Rank by (cost, job order): independent of the number of threads.
        let mut ranked: Vec<(usize, Node)> =
            results.into_iter().enumerate().filter_map(|(i, n)| n.map(|n| (i, n))).collect();
        ranked.sort_by(|a, b| a.1.cost.total_cmp(&b.1.cost).then(a.0.cmp(&b.0)));
        let mut next: Vec<Node> = Vec::with_capacity(cfg.search.beam_width);
        // Physical space: at most `search.children` continuations of one parent, so that the
        // beam keeps several different prefixes (0: no limit; the report grid has none).
        let cap = match cfg.space() {
            Space::Physical if cfg.search.children > 0 && beam.len() > 1 => cfg.search.children,
            _ => usize::MAX,
        };
        let mut children = vec![0usize; beam.len()];
        for (i, node) in ranked {
            if next.len() == cfg.search.beam_width {
                break;
            }
            let parent = jobs[i].0;
            if children[parent] < cap && !next.iter().any(|kept| same_point(&kept.cp, &node.cp)) {
                children[parent] += 1;
                next.push(node);
            }
        }
        if next.is_empty() {
            return Err(DesignError::Infeasible {
                reason: format!(
                    "no continuation of stage {} keeps |alpha| < {} deg{}{}",
                    beam[0].stages.len() + 1,
                    cfg.constraints.max_abs_alpha_deg,
                    cfg.constraints.min_depth_m.map_or(String::new(), |d| format!(", depth >= {d} m")),
                    cfg.constraints.max_depth_m.map_or(String::new(), |d| format!(", depth <= {d} m")),
                ),
            });
        }
        beam = next;
    }
    Ok((beam.into_iter().map(|n| (n.stages, n.cost)).collect(), evaluations))
}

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
        let setup = Setup::observed(file, cfg, obs)?;
        check_baseline(&setup, cfg)?;
        let clock = std::time::Instant::now();
        let mut feasible = finalists(&setup, cfg, progress)?;
        let t_search = clock.elapsed().as_secs_f64();
        let mut optimal = match cfg.space() {
            Space::ReportGrid => {
                let best = feasible.swap_remove(0);
                if cfg.search.refine { refine(&setup, cfg, best)? } else { best }
            }
            Space::Physical => {
                feasible.truncate(cfg.search.starts);
                if cfg.search.refine {
                    multistart::refine_all(&setup, &multistart::Objective::Nominal, cfg, feasible)?.0
                } else {
                    feasible.swap_remove(0)
                }
            }
        };
        optimal.timings = (t_search, clock.elapsed().as_secs_f64() - t_search);
        let conventional = conventional_for(&setup, cfg, optimal.duration)?;
        Ok((optimal, conventional))
    })
}

/// Runs `run` on `search.threads` threads (0: rayon's global pool).
pub(crate) fn with_threads<T: Send>(
    cfg: &DesignConfig,
    run: impl FnOnce() -> Result<T, DesignError> + Send,
) -> Result<T, DesignError> {
    if cfg.search.threads > 0 {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(cfg.search.threads).build().map_err(|e| {
            DesignError::Infeasible { reason: format!("cannot start {} threads: {e}", cfg.search.threads) }
        })?;
        pool.install(run)
    } else {
        run()
    }
}

/// The baseline over the shortest schedule of the search space: a baseline that cannot be
/// evaluated is named before the search, not after it.
pub(crate) fn check_baseline(setup: &Setup, cfg: &DesignConfig) -> Result<(), DesignError> {
    let shortest = cfg.grid.stages as f64 * cfg.stage_time_range().0;
    baseline(setup, cfg, shortest).map(|_| ())
}

/// The conventional input over `duration`, evaluated.
pub(crate) fn conventional_for(setup: &Setup, cfg: &DesignConfig, duration: f64) -> Result<DesignResult, DesignError> {
    let (conv, e) = baseline(setup, cfg, duration)?;
    Ok(DesignResult::new(Vec::new(), conv, duration, e, 0))
}

/// The search's final beam re-evaluated at the final tolerance without the prior: the feasible
/// designs, best first (ties by the beam's order, independent of the number of threads).
pub(crate) fn finalists(
    setup: &Setup,
    cfg: &DesignConfig,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Vec<DesignResult>, DesignError> {
    let (finalists, evaluations) = search(setup, cfg, progress)?;
    let evaluated: Vec<Result<(usize, DesignResult), DesignError>> = finalists
        .par_iter()
        .enumerate()
        .map(|(i, (stages, _))| {
            let (schedule, duration) = schedule_of_records(stages, setup)?;
            let e = setup.evaluate(cfg, &schedule, duration)?;
            Ok((i, DesignResult::new(stages.clone(), schedule, duration, e, evaluations)))
        })
        .collect();
    let mut feasible: Vec<(usize, DesignResult)> = Vec::new();
    for r in evaluated {
        let (i, d) = r?;
        if d.constraints_ok {
            feasible.push((i, d));
        }
    }
    feasible.sort_by(|a, b| a.1.cost.total_cmp(&b.1.cost).then(a.0.cmp(&b.0)));
    if feasible.is_empty() {
        return Err(DesignError::Infeasible {
            reason: "no finalist satisfies the constraints at the final tolerance".into(),
        });
    }
    Ok(feasible.into_iter().map(|(_, d)| d).collect())
}

/// The schedule of a design's stage records (the report grid's pulses, or the physical stages)
/// and its duration (s).
pub(crate) fn schedule_of_records(stages: &[StageRecord], setup: &Setup) -> Result<(Schedule, f64), DesignError> {
    let decisions: Option<Vec<Decision>> = stages.iter().map(|s| s.decision).collect();
    Ok(match decisions {
        Some(d) => schedule_of(&d, setup.trim, setup.capacity)?,
        None => {
            let c: Vec<StageChoice> = stages.iter().map(|s| s.stage).collect();
            schedule_of_stages(&c, setup.capacity)?
        }
    })
}

/// The conventional baseline over `duration` and its evaluation; any failure is
/// [`DesignError::Baseline`], naming the baseline's keys.
fn baseline(setup: &Setup, cfg: &DesignConfig, duration: f64) -> Result<(Schedule, Evaluation), DesignError> {
    let cv = &cfg.conventional;
    let fail = |reason: String| DesignError::Baseline {
        file: cfg.source_name().to_string(),
        half_periods: cv.half_periods,
        rate_g_per_s: cv.rate_g_per_s,
        duration,
        reason,
    };
    let conv = conventional(setup.trim, setup.climb, duration, cv.half_periods, cv.rate_g_per_s * 1e-3, setup.capacity)
        .map_err(|e| fail(e.to_string()))?;
    let e = setup.evaluate(cfg, &conv, duration).map_err(|e| fail(e.to_string()))?;
    Ok((conv, e))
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
    Setup::observed(file, cfg, obs)?.evaluate(cfg, schedule, duration)
}

#[cfg(test)]
mod tests {
    use super::*;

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

    /// A schedule shorter than the sample interval is evaluated as an error naming both.
    #[test]
    fn a_schedule_without_samples_is_named() {
        let mut cfg = DesignConfig::default();
        cfg.experiment.sample_interval_s = 5.0;
        let file = VehicleFile::report();
        let setup = Setup::new(&file, &cfg).unwrap();
        let s = conventional(setup.trim, setup.climb, 4.0, 1, 0.004, 1.0).unwrap();
        let e = setup.evaluate(&cfg, &s, 4.0).unwrap_err();
        assert_eq!(
            e,
            DesignError::Sensitivity(sensitivity::SensitivityError::NoSamples { sample_interval: 5.0, duration: 4.0 })
        );
    }
}
