//! Dive by dive (`glider identify --model slocum --per dive`): every underwater stretch of the
//! log (a Slocum dive, surface to surface, with all its yos) identified on its own, with the
//! same parameters, outputs and window as the joint fit, and the spread of the estimates
//! against their standard errors: a parameter that is constant over the mission spreads by
//! about its standard error; one that spreads by many is not constant (or not resolved).
use super::fit::{RigidConfig, RigidFit, identify_rigid};
use super::flight::{Logged, Plan};
use super::report::RigidReport;
use super::vehicle::SlocumVehicle;
use crate::FlightError;
use crate::log::FlightLog;
use lsq_solver::LeastSquares;
use serde::Serialize;
use std::ops::Range;

/// One dive's own fit.
#[derive(Debug, Clone)]
pub struct DiveFit {
    /// The dive's samples in the log.
    pub samples: Range<usize>,
    /// The dive's log (the samples `samples` of the whole log).
    pub log: FlightLog,
    /// Its fit, or why it has none (too few samples in the window, no convergence ...).
    pub fit: Result<RigidFit, FlightError>,
}

/// The stretches of `log` (as the joint fit flies them), each identified on its own, on as many
/// threads as the machine has (the dives are independent: the result does not depend on the
/// number of threads).
pub fn identify_rigid_per_dive<S: LeastSquares + Sync>(
    log: &FlightLog,
    source: &str,
    vehicle: &SlocumVehicle,
    config: &RigidConfig,
    solver: &S,
) -> Result<Vec<DiveFit>, FlightError> {
    let logged = Logged::from_log(log, source, config.rho0)?;
    let (lo, hi) = config.window;
    let fitted: Vec<bool> = logged.pressure_dbar.iter().map(|d| (lo..=hi).contains(d)).collect();
    let plan = Plan::new(&logged, config.surface_m, &fitted);
    let one = |k: usize| {
        let r = plan.stretches[k].clone();
        let dive = log.slice(r.clone());
        let fit = identify_rigid(&dive, &format!("{source}, dive {}", k + 1), vehicle, config, solver);
        DiveFit { samples: r, log: dive, fit }
    };
    let n = plan.stretches.len();
    let threads = std::thread::available_parallelism().map_or(1, |t| t.get()).min(n.max(1));
    let mut done: Vec<(usize, DiveFit)> = std::thread::scope(|s| {
        let workers: Vec<_> = (0..threads)
            .map(|w| {
                let one = &one;
                s.spawn(move || (w..n).step_by(threads).map(|k| (k, one(k))).collect::<Vec<_>>())
            })
            .collect();
        workers.into_iter().flat_map(|h| h.join().expect("a dive's fit does not panic")).collect()
    });
    done.sort_by_key(|(k, _)| *k);
    Ok(done.into_iter().map(|(_, d)| d).collect())
}

/// One dive in the report.
#[derive(Debug, Clone, Serialize)]
pub struct DiveReport {
    /// 1-based, in log order.
    pub dive: usize,
    /// Time of its first and last sample (s).
    pub time_s: [f64; 2],
    /// Its report (`None` when it has no fit).
    pub report: Option<RigidReport>,
    /// Why it has no fit.
    pub error: Option<String>,
}

/// The spread of one parameter over the dives that have a fit.
#[derive(Debug, Clone, Serialize)]
pub struct Spread {
    /// Parameter.
    pub name: &'static str,
    /// Dives with a fit.
    pub dives: usize,
    /// Mean of the estimates.
    pub mean: f64,
    /// Their standard deviation (0 for one dive).
    pub sd: f64,
    /// The rms of their corrected standard errors.
    pub std_error_corrected_rms: f64,
}

/// Every dive's fit and the spread of each parameter.
#[derive(Debug, Clone, Serialize)]
pub struct PerDiveReport {
    /// The dives.
    pub dives: Vec<DiveReport>,
    /// Per parameter, the spread over the fitted dives.
    pub spread: Vec<Spread>,
}

impl PerDiveReport {
    /// The report of `dives` (named after `source`).
    pub fn new(dives: &[DiveFit], source: &str) -> Self {
        let reports: Vec<DiveReport> = dives
            .iter()
            .enumerate()
            .map(|(k, d)| {
                let name = format!("{source}, dive {}", k + 1);
                let time_s = [d.log.time_s[0], d.log.time_s[d.log.len() - 1]];
                match &d.fit {
                    Ok(fit) => DiveReport {
                        dive: k + 1,
                        time_s,
                        report: Some(RigidReport::new(fit, &d.log, &name)),
                        error: None,
                    },
                    Err(e) => DiveReport { dive: k + 1, time_s, report: None, error: Some(e.to_string()) },
                }
            })
            .collect();
        let fitted: Vec<&RigidReport> = reports.iter().filter_map(|d| d.report.as_ref()).collect();
        let spread = fitted
            .first()
            .map(|first| {
                (0..first.estimates.len())
                    .map(|j| {
                        let n = fitted.len();
                        let values: Vec<f64> = fitted.iter().map(|r| r.estimates[j].estimate).collect();
                        let mean = values.iter().sum::<f64>() / n as f64;
                        let sd = if n > 1 {
                            (values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt()
                        } else {
                            0.0
                        };
                        let se2 = fitted.iter().map(|r| r.estimates[j].std_error_corrected.powi(2)).sum::<f64>();
                        Spread {
                            name: first.estimates[j].name,
                            dives: n,
                            mean,
                            sd,
                            std_error_corrected_rms: (se2 / n as f64).sqrt(),
                        }
                    })
                    .collect()
            })
            .unwrap_or_default();
        Self { dives: reports, spread }
    }
}
