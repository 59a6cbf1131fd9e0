//! Robust (expected, Bayesian) design: the criterion averaged over coefficient samples drawn
//! from a prior, because the coefficients an optimal design assumes are the unknowns.
//!
//! The prior is a mean and a standard deviation per coefficient ([`Prior`]); its samples are
//! independent normals from a seeded ChaCha8 stream. Every sample is its own vehicle: its own
//! trim fills and initial steady glide at the configured glide angle and speed, the schedule's
//! absolute commands applied from there (what `glider fisher --params sample.toml` computes).
//! The constraints (|alpha|, depth) are checked at the prior mean (the `--params` vehicle).
//!
//! **Cost bound.** The search (dynamic programming) runs once at the prior mean; its
//! finalists and the nominal optimum start the refinement of the mean criterion over the
//! prior's `2 d` cubature points (default; `d` the coefficients with a positive sd) or over
//! `search_samples` random samples (each gradient costs one propagation per variable and
//! point, so a few); the reported mean, worst and nominal costs of both designs are over
//! `samples` independent random samples (many: one evaluation each).
use crate::baseline::{check_baseline, conventional_for};
use crate::problem::DesignProblem;
use crate::refine::{Objective, refine_all};
use crate::result::DesignResult;
use crate::search::finalists;
use crate::threads::with_threads;
use crate::{DesignConfig, DesignError, Observation, Space};
use ballast_actuator::show_number;
use glider_model::{Parameter, VehicleFile};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// A normal prior of one coefficient.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PriorEntry {
    /// The coefficient.
    pub parameter: Parameter,
    /// Its mean.
    pub mean: f64,
    /// Its standard deviation (in its units; 0 keeps it at the mean).
    pub sd: f64,
}

/// Independent normal priors of some coefficients (the others stay at the vehicle file's).
#[derive(Debug, Clone, PartialEq)]
pub struct Prior {
    /// The coefficients, in the order their normals are drawn.
    pub entries: Vec<PriorEntry>,
}

/// One coefficient of a prior file: mean (default: the vehicle file's value) and sd.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct EntryFile {
    mean: Option<f64>,
    sd: Option<f64>,
}

/// A prior file (every key other than `relative_sd` is a coefficient's table).
#[derive(Debug, Deserialize)]
struct PriorFile {
    relative_sd: Option<f64>,
    #[serde(flatten)]
    coefficients: BTreeMap<String, EntryFile>,
}

impl Prior {
    /// Parses a prior file (TOML): an optional `relative_sd` (the sd of every coefficient of
    /// `estimated` without one of its own, as a fraction of |mean|) and one table per
    /// coefficient, `[k_l]` with `mean` (default: `file`'s value) and `sd`.
    pub fn from_toml_str(
        text: &str,
        source: &str,
        file: &VehicleFile,
        estimated: &[Parameter],
    ) -> Result<Self, DesignError> {
        let p: PriorFile = toml::from_str(text).map_err(|e| DesignError::Config {
            file: source.into(),
            message: glider_model::params::toml_message(&e, text),
        })?;
        let bad = |field: String, value: f64, reason: &str| DesignError::Invalid {
            file: source.into(),
            field,
            value: value.to_string(),
            reason: reason.into(),
        };
        if let Some(r) = p.relative_sd
            && !(r.is_finite() && r >= 0.0)
        {
            return Err(bad("relative_sd".into(), r, "must be a non-negative fraction"));
        }
        let value = |q: Parameter| {
            let (mut v, mut h) = (file.vehicle, file.hydrodynamics);
            *q.slot(&mut v, &mut h)
        };
        let mut entries = Vec::new();
        for (name, e) in &p.coefficients {
            let parameter: Parameter = name.parse().map_err(|_| DesignError::Invalid {
                file: source.into(),
                field: name.clone(),
                value: "a table".into(),
                reason: "not a coefficient name (k_l0, k_l, k_d0, k_d, k_m0, k_m, ...)".into(),
            })?;
            let mean = e.mean.unwrap_or_else(|| value(parameter));
            let Some(sd) = e.sd.or(p.relative_sd.map(|r| r * mean.abs())) else {
                return Err(DesignError::Invalid {
                    file: source.into(),
                    field: format!("{name}.sd"),
                    value: "missing".into(),
                    reason: "give sd, or relative_sd for the whole file".into(),
                });
            };
            entries.push(PriorEntry { parameter, mean, sd });
        }
        if let Some(r) = p.relative_sd {
            for &q in estimated {
                if !entries.iter().any(|e| e.parameter == q) {
                    let mean = value(q);
                    entries.push(PriorEntry { parameter: q, mean, sd: r * mean.abs() });
                }
            }
        }
        let prior = Self { entries };
        prior.check(source)?;
        Ok(prior)
    }

    /// The prior of an identification: its estimates as means and its standard errors as
    /// standard deviations (`glider identify --json`: `parameters`, `estimate`, `std_error`).
    pub fn from_estimates(names: &[String], mean: &[f64], sd: &[f64], source: &str) -> Result<Self, DesignError> {
        if names.len() != mean.len() || names.len() != sd.len() {
            return Err(DesignError::Config {
                file: source.into(),
                message: format!(
                    "{} parameters, {} estimates and {} standard errors: one of each per parameter",
                    names.len(),
                    mean.len(),
                    sd.len()
                ),
            });
        }
        let mut entries = Vec::new();
        for ((name, &mean), &sd) in names.iter().zip(mean).zip(sd) {
            // Unknowns of the initial state (omega2_0, ..., depth0) are not coefficients.
            if let Ok(parameter) = name.parse::<Parameter>() {
                entries.push(PriorEntry { parameter, mean, sd });
            }
        }
        let prior = Self { entries };
        prior.check(source)?;
        Ok(prior)
    }

    fn check(&self, source: &str) -> Result<(), DesignError> {
        for e in &self.entries {
            if !(e.mean.is_finite() && e.sd.is_finite() && e.sd >= 0.0) {
                return Err(DesignError::Invalid {
                    file: source.into(),
                    field: e.parameter.name().into(),
                    value: format!("mean {}, sd {}", e.mean, e.sd),
                    reason: "the mean must be finite and the sd finite and non-negative".into(),
                });
            }
            if e.mean.abs() + 4.0 * e.sd > MAX_PRIOR_COEFFICIENT {
                return Err(DesignError::Invalid {
                    file: source.into(),
                    field: e.parameter.name().into(),
                    value: format!("mean {}, sd {}", show_number(e.mean), show_number(e.sd)),
                    reason: format!(
                        "|mean| + 4 sd must be at most {MAX_PRIOR_COEFFICIENT:e}: beyond it the equations are so \
                         stiff that every sample's run takes the whole step budget"
                    ),
                });
            }
        }
        if self.entries.is_empty() {
            return Err(DesignError::Config { file: source.into(), message: "the prior names no coefficient".into() });
        }
        Ok(())
    }

    /// `n` vehicles with coefficients drawn from the prior, from `seed`; the normals are used
    /// sample by sample, in the order of `entries`.
    pub fn samples(&self, file: &VehicleFile, n: usize, seed: u64) -> Vec<VehicleFile> {
        let mut z = sensitivity::NormalStream::new(seed);
        (0..n)
            .map(|_| {
                let mut f = file.clone();
                for e in &self.entries {
                    let x = e.mean + e.sd * z.next().expect("an endless stream");
                    *e.parameter.slot(&mut f.vehicle, &mut f.hydrodynamics) = x;
                }
                f
            })
            .collect()
    }
}

impl Prior {
    /// The cubature points of the prior: for each of the `d` coefficients with a positive sd,
    /// the mean moved by `+- sqrt(d) sd` along it alone (`2 d` vehicles, equal weights). The
    /// mean over them integrates every polynomial of degree 3 exactly under the normal prior
    /// (the third-degree spherical-radial rule; Arasaratnam and Haykin, *Cubature Kalman
    /// filters*, IEEE Trans. Automat. Contr. 54, 2009).
    pub fn cubature(&self, file: &VehicleFile) -> Vec<VehicleFile> {
        let mut centre = file.clone();
        for e in &self.entries {
            *e.parameter.slot(&mut centre.vehicle, &mut centre.hydrodynamics) = e.mean;
        }
        let uncertain: Vec<&PriorEntry> = self.entries.iter().filter(|e| e.sd > 0.0).collect();
        let r = (uncertain.len() as f64).sqrt();
        let mut out = Vec::with_capacity(2 * uncertain.len());
        for e in &uncertain {
            for sign in [1.0, -1.0] {
                let mut f = centre.clone();
                *e.parameter.slot(&mut f.vehicle, &mut f.hydrodynamics) = e.mean + sign * r * e.sd;
                out.push(f);
            }
        }
        if out.is_empty() {
            out.push(centre);
        }
        out
    }
}

/// The largest |mean| + 4 sd of a prior's coefficient (in the vehicle file's units; the
/// report's largest, K_L, is 132.5): with K_L = 1e5 a single run of the design takes the whole
/// 1,000,000-step budget, and a robust design makes thousands of runs (`[k_l] mean = 1e5` did
/// not return).
pub const MAX_PRIOR_COEFFICIENT: f64 = 1e4;

/// The most prior samples of each kind (reported, searched) one robust design takes: each is a
/// vehicle the design is propagated for, and with 10,000 the reported mean is known to 1 % of
/// the samples' spread.
pub const MAX_PRIOR_SAMPLES: usize = 10_000;

/// How a robust design is run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RobustOptions {
    /// Samples of the reported statistics.
    pub samples: usize,
    /// Random samples of the criterion the refinement minimises (independent of the reported
    /// ones); 0: the prior's cubature points ([`Prior::cubature`]).
    pub search_samples: usize,
    /// Seed of the samples.
    pub seed: u64,
}

/// The criterion of one design over the prior.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PriorCosts {
    /// Mean over the samples.
    pub mean: f64,
    /// Largest over the samples.
    pub worst: f64,
    /// At the prior mean (the `--params` vehicle).
    pub nominal: f64,
}

/// A robust design, the nominal one, and both over the prior.
#[derive(Debug, Clone)]
pub struct RobustResult {
    /// The design minimising the mean criterion over the search samples.
    pub robust: DesignResult,
    /// The design optimal at the prior mean.
    pub nominal: DesignResult,
    /// The conventional input over the robust design's duration.
    pub conventional: DesignResult,
    /// The robust design over the reported samples.
    pub robust_costs: PriorCosts,
    /// The nominal design over the reported samples.
    pub nominal_costs: PriorCosts,
}

/// The robust design (physical search space only).
pub fn design_robust(
    file: &VehicleFile,
    cfg: &DesignConfig,
    obs: &Observation,
    prior: &Prior,
    opt: &RobustOptions,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<RobustResult, DesignError> {
    cfg.validate(cfg.source_name())?;
    if cfg.space() != Space::Physical {
        return Err(DesignError::Invalid {
            file: cfg.source_name().into(),
            field: "search.space".into(),
            value: cfg.search.space.to_string(),
            reason: "a robust design (a prior) needs the physical space".into(),
        });
    }
    if opt.samples == 0 {
        return Err(DesignError::Invalid {
            file: "<prior>".into(),
            field: "samples".into(),
            value: "0".into(),
            reason: "the reported statistics need at least 1 sample".into(),
        });
    }
    for (field, n) in [("samples", opt.samples), ("search_samples", opt.search_samples)] {
        if n > MAX_PRIOR_SAMPLES {
            return Err(DesignError::Invalid {
                file: "<prior>".into(),
                field: field.into(),
                value: n.to_string(),
                reason: format!(
                    "at most {MAX_PRIOR_SAMPLES} (each sample is a vehicle the design is propagated for; with \
                     {MAX_PRIOR_SAMPLES} the reported mean is known to 1 % of the spread)"
                ),
            });
        }
    }
    with_threads(cfg, || {
        let problem = DesignProblem::observed(file, cfg, obs)?;
        check_baseline(&problem, cfg)?;
        // One stream: the reported samples first, then the search's.
        let drawn = prior.samples(file, opt.samples + opt.search_samples, opt.seed);
        let problems: Vec<Result<DesignProblem, DesignError>> =
            drawn.par_iter().map(|f| DesignProblem::observed(f, cfg, obs)).collect();
        let mut all = Vec::with_capacity(problems.len());
        for (k, s) in problems.into_iter().enumerate() {
            all.push(s.map_err(|e| DesignError::Infeasible {
                reason: format!("prior sample {k} (seed {}): {e}", opt.seed),
            })?);
        }
        let mut search_problems = all.split_off(opt.samples);
        if opt.search_samples == 0 {
            let points: Vec<Result<DesignProblem, DesignError>> =
                prior.cubature(file).par_iter().map(|f| DesignProblem::observed(f, cfg, obs)).collect();
            search_problems = Vec::with_capacity(points.len());
            for (k, s) in points.into_iter().enumerate() {
                search_problems
                    .push(s.map_err(|e| DesignError::Infeasible { reason: format!("prior cubature point {k}: {e}") })?);
            }
        }
        let mut starts = finalists(&problem, cfg, progress)?;
        starts.truncate(cfg.search.starts);
        let nominal = refine_all(&problem, &Objective::Nominal, cfg, starts.clone())?.0;
        starts.push(nominal.clone());
        let robust = refine_all(&problem, &Objective::Mean(&search_problems), cfg, starts)?.0;
        let stats = |d: &DesignResult| -> Result<PriorCosts, DesignError> {
            let costs: Vec<Result<f64, DesignError>> =
                all.par_iter().map(|s| s.evaluate(&d.schedule, d.duration).map(|e| e.cost)).collect();
            let (mut sum, mut worst) = (0.0, f64::NEG_INFINITY);
            for c in costs {
                let c = c?;
                sum += c;
                worst = worst.max(c);
            }
            Ok(PriorCosts { mean: sum / all.len() as f64, worst, nominal: d.cost })
        };
        let (robust_costs, nominal_costs) = (stats(&robust)?, stats(&nominal)?);
        let conventional = conventional_for(&problem, cfg, robust.duration)?;
        Ok(RobustResult { robust, nominal, conventional, robust_costs, nominal_costs })
    })
}
