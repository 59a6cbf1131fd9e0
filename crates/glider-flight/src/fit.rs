//! Calibration of a flight model (the steady one by [`calibrate`], any by [`calibrate_with`]):
//! Levenberg-Marquardt on the vertical-speed residuals (plus, optionally, weighted
//! speed-through-water residuals), every step a linear least-squares problem solved through the
//! [`LeastSquares`] trait, with the model's exact Jacobian (for the steady model that of
//! [`flight_with_gradient`](super::model::flight_with_gradient)). Standard errors are
//! s^2 (J^T J)^-1 at the optimum.
//!
//! The cost is gliderflight's: sum over the samples in the depth window of (w - dh/dt)^2, with
//! w = 0 where the model has no steady flight (those residuals do not depend on the
//! parameters), plus `weight` times sum (U - U_adcp)^2 over the window samples with an ADCP
//! speed. [`calibrate_segments`] fits one constant (V_g or m_g) per segment of the log (per
//! dive or per period, [`super::profiles`]) with the others shared.
//!
//! What the data can determine is checked twice: a window without vertical motion is an error
//! ([`FlightError::NoVerticalMotion`]); a window without dives or without climbs, or a Jacobian
//! whose column-scaled condition number exceeds [`CONDITION_WARNING`], gives a warning in
//! [`FlightFit::warnings`]; a numerically rank-deficient Jacobian is an error naming the
//! parameters ([`FlightError::NotIdentifiable`]).
use super::FlightError;
use super::config::{FitConfig, check_config};
use super::flight_model::{FlightModel, SteadySlocum};
use super::log::FlightLog;
use super::model::{FlightInput, FlightParam, FlightParams, steady_flight};
use super::problem::{Problem, identifiability, levenberg_marquardt_fit};
use super::profiles::Segment;
use super::result::{AdcpComparison, CORRELATION_LIMIT, FlightFit, SegmentEstimate};
use lsq_solver::LeastSquares;
use nalgebra::DMatrix;

/// A column-scaled Jacobian condition number above this gives a warning: a relative change of
/// the data of 1e-6 may then move some combination of the parameters by order one.
pub const CONDITION_WARNING: f64 = 1e6;
/// The largest median |dh/dt| over the depth window a log may have (m/s): gliders fly at
/// 0.05-0.3 m/s vertically. Beyond it the log's units are wrong (times scaled by 1e-9 gave
/// C_d0 = 1.2e-19 without a word); single spikes of a pressure glitch do not move the median.
pub const MAX_MEDIAN_SPEED: f64 = 2.0;
/// |dh/dt| above which a window sample counts as moving (m/s) for the coverage checks (a
/// glider's vertical speed is 0.05-0.3 m/s; the CTD's pressure noise gives a few mm/s).
pub const MOVING_SPEED: f64 = 0.02;

/// Calibrates the steady flight model on `log` with `solver` for every linear step.
pub fn calibrate<S: LeastSquares>(log: &FlightLog, config: &FitConfig, solver: &S) -> Result<FlightFit, FlightError> {
    fit(&SteadySlocum, log, config, None, solver)
}

/// Calibrates `model` (the steady or the dynamic Slocum model, or any model of the same
/// constants and inputs) on `log`.
pub fn calibrate_with<M: SlocumModel, S: LeastSquares>(
    model: &M,
    log: &FlightLog,
    config: &FitConfig,
    solver: &S,
) -> Result<FlightFit, FlightError> {
    fit(model, log, config, None, solver)
}

/// [`calibrate_segments`] for any model of the Slocum's constants and inputs.
pub fn calibrate_segments_with<M: SlocumModel, S: LeastSquares>(
    model: &M,
    log: &FlightLog,
    config: &FitConfig,
    param: FlightParam,
    segments: &[Segment],
    solver: &S,
) -> Result<FlightFit, FlightError> {
    fit(model, log, config, Some((param, segments)), solver)
}

/// A flight model of the Slocum's constants ([`FlightParams`]) and sample inputs
/// ([`FlightInput`]): what [`calibrate_with`] fits.
pub trait SlocumModel: FlightModel<Param = FlightParam, Params = FlightParams, Input = FlightInput> + Copy {}

impl<M: FlightModel<Param = FlightParam, Params = FlightParams, Input = FlightInput> + Copy> SlocumModel for M {}

/// Calibrates with `param` fitted separately on each of `segments` (sample ranges of `log`) and
/// the constants of `config.fit` shared; samples outside every segment are not fitted. A sample
/// in two segments (a turning point) belongs to the first.
pub fn calibrate_segments<S: LeastSquares>(
    log: &FlightLog,
    config: &FitConfig,
    param: FlightParam,
    segments: &[Segment],
    solver: &S,
) -> Result<FlightFit, FlightError> {
    fit(&SteadySlocum, log, config, Some((param, segments)), solver)
}

fn fit<M: SlocumModel, S: LeastSquares>(
    model: &M,
    log: &FlightLog,
    config: &FitConfig,
    per: Option<(FlightParam, &[Segment])>,
    solver: &S,
) -> Result<FlightFit, FlightError> {
    check_config(config, per.map(|(q, _)| q))?;
    let w_all = log.observed_vertical_speed(config.rho0);
    let in_depth = |i: usize| w_all[i].is_finite() && (config.min_depth..=config.max_depth).contains(&log.depth_m(i));
    // Segments without a sample in the depth window (a short last period, a shallow dive) are
    // left out and named in the warnings.
    let mut left_out: Vec<String> = Vec::new();
    let kept: Option<(FlightParam, Vec<Segment>)> = per.map(|(q, segments)| {
        let (keep, out): (Vec<Segment>, Vec<Segment>) =
            segments.iter().cloned().partition(|s| (s.start..=s.end.min(log.len().saturating_sub(1))).any(in_depth));
        left_out = out.into_iter().map(|s| s.label).collect();
        (q, keep)
    });
    let per = kept.as_ref().map(|(q, s)| (*q, s.as_slice()));
    let mut segment_of_sample: Vec<Option<usize>> = Vec::new();
    if let Some((_, segments)) = per {
        if segments.is_empty() {
            return Err(FlightError::NoSegments);
        }
        segment_of_sample = vec![None; log.len()];
        for (k, s) in segments.iter().enumerate() {
            for slot in &mut segment_of_sample[s.start..=s.end.min(log.len() - 1)] {
                slot.get_or_insert(k);
            }
        }
    }
    let in_segment = |i: usize| per.is_none() || segment_of_sample[i].is_some();
    let window: Vec<usize> = (0..log.len()).filter(|&i| in_depth(i) && in_segment(i)).collect();
    let n = config.fit.len();
    let unknowns = n + per.map_or(0, |(_, s)| s.len());
    if window.len() <= unknowns {
        return Err(FlightError::EmptyWindow {
            min: config.min_depth,
            max: config.max_depth,
            samples: window.len(),
            needed: unknowns + 1,
        });
    }
    let segment: Vec<usize> =
        window.iter().map(|&i| segment_of_sample.get(i).copied().flatten().unwrap_or(0)).collect();
    let mut segment_samples = vec![0usize; per.map_or(0, |(_, s)| s.len())];
    if per.is_some() {
        for &k in &segment {
            segment_samples[k] += 1;
        }
    }
    if let Some((_, segments)) = per
        && let Some(k) = segment_samples.iter().position(|&count| count == 0)
    {
        return Err(FlightError::EmptySegment {
            label: segments[k].label.clone(),
            min: config.min_depth,
            max: config.max_depth,
        });
    }
    let mut speeds: Vec<f64> = window.iter().map(|&i| w_all[i].abs()).collect();
    let mid = speeds.len() / 2;
    let median = *speeds.select_nth_unstable_by(mid, f64::total_cmp).1;
    if median > MAX_MEDIAN_SPEED {
        return Err(FlightError::ImplausibleSpeed { median });
    }
    let dives = window.iter().filter(|&&i| log.pitch_rad[i] < 0.0 && w_all[i] < -MOVING_SPEED).count();
    let climbs = window.iter().filter(|&&i| log.pitch_rad[i] > 0.0 && w_all[i] > MOVING_SPEED).count();
    if dives + climbs == 0 {
        let rms = (window.iter().map(|&i| w_all[i] * w_all[i]).sum::<f64>() / window.len() as f64).sqrt();
        return Err(FlightError::NoVerticalMotion { samples: window.len(), rms });
    }
    let adcp: Vec<(usize, f64)> = match (&log.u_adcp_m_s, config.adcp_weight) {
        (Some(u), Some(_)) => window.iter().enumerate().filter_map(|(k, &i)| u[i].map(|v| (k, v))).collect(),
        (None, Some(_)) => return Err(FlightError::NoAdcp),
        _ => Vec::new(),
    };
    let outside = per.map_or(0, |(_, s)| s.len());
    let problem = Problem {
        model: *model,
        time_s: &log.time_s,
        inputs: (0..log.len()).map(|i| log.input(i)).collect(),
        w_obs: window.iter().map(|&i| w_all[i]).collect(),
        set_of: (0..log.len()).map(|i| segment_of_sample.get(i).copied().flatten().unwrap_or(outside)).collect(),
        window: window.clone(),
        segment,
        per: per.map(|(q, s)| (q, s.len())),
        adcp,
        adcp_weight: config.adcp_weight.unwrap_or(0.0),
        fit: &config.fit,
        initial: config.initial,
    };
    let mut labels: Vec<String> = config.fit.iter().map(|q| q.name().to_string()).collect();
    let mut x0: Vec<f64> = config.fit.iter().map(|q| config.initial.get(*q)).collect();
    if let Some((q, segments)) = per {
        labels.extend(segments.iter().map(|s| format!("{q}[{}]", s.label)));
        x0.extend(segments.iter().map(|_| config.initial.get(q)));
    }
    let names: Vec<&str> = labels.iter().map(String::as_str).collect();
    // Approach on the continued model (stalled samples keep a gradient), finish on the physical
    // one (gliderflight's cost: U = w = 0 where there is no steady flight).
    let (x1, it1) = if model.has_continuation() {
        levenberg_marquardt_fit(&problem, solver, &names, x0, true, config.max_iterations)?
    } else {
        (x0, 0)
    };
    let (x, it2) = levenberg_marquardt_fit(&problem, solver, &names, x1, false, config.max_iterations)?;
    let ps = problem.params_at(&x)?;
    let (r, (a, b)) = problem.system(&ps, false)?;
    let flights = problem.flights(&ps, false, false)?;
    let cost = r.norm_squared();
    // Covariance from the Jacobian at the optimum (this solve also performs the rank test).
    let final_step = solver.solve(&a, &b, &names).map_err(|e| identifiability(e, unknowns))?;
    let s2 = cost / (r.len() - unknowns) as f64;
    let cov = &final_step.cov_unscaled * s2;
    let se_all: Vec<f64> = (0..unknowns).map(|k| cov[(k, k)].sqrt()).collect();
    let correlation = DMatrix::from_fn(n, n, |a, b| cov[(a, b)] / (se_all[a] * se_all[b]));
    let sv = &final_step.scaled_singular_values;
    let condition_number = sv[0] / sv[sv.len() - 1];
    let mut unidentifiable_pairs = Vec::new();
    for a in 0..n {
        for b in a + 1..n {
            if correlation[(a, b)].abs() > CORRELATION_LIMIT {
                unidentifiable_pairs.push((config.fit[a], config.fit[b], correlation[(a, b)]));
            }
        }
    }
    let m = problem.window.len();
    let w_sq: f64 = r.rows(0, m).norm_squared();
    let samples_without_flight = flights.iter().filter(|f| !f.flight.flies).count();
    let mut params = ps[0];
    let (mut per_segment, mut segment_params) = (None, Vec::new());
    if let Some((q, segments)) = per {
        let mut sq = vec![0.0; segments.len()];
        for (i, &k) in problem.segment.iter().enumerate() {
            sq[k] += r[i] * r[i];
        }
        let estimates = segments
            .iter()
            .enumerate()
            .map(|(k, s)| SegmentEstimate {
                label: s.label.clone(),
                time_s: (log.time_s[s.start], log.time_s[s.end.min(log.len() - 1)]),
                samples: segment_samples[k],
                value: x[n + k],
                std_error: se_all[n + k],
                rms_vertical_speed: (sq[k] / segment_samples[k] as f64).sqrt(),
            })
            .collect::<Vec<_>>();
        params.set(q, estimates.iter().map(|e| e.value).sum::<f64>() / estimates.len() as f64)?;
        per_segment = Some((q, estimates));
        segment_params = ps;
    }
    let mut warnings = Vec::new();
    if !left_out.is_empty() {
        warnings
            .push(format!("segments without a sample in the depth window were not fitted: {}", left_out.join(", ")));
    }
    match (dives, climbs) {
        (0, _) => warnings.push(coverage_warning("dives", "climbs")),
        (_, 0) => warnings.push(coverage_warning("climbs", "dives")),
        _ => {}
    }
    if condition_number > CONDITION_WARNING {
        warnings.push(format!(
            "the fit is ill-conditioned (column-scaled condition number {condition_number:.3e} > {CONDITION_WARNING:e}): \
             some combination of [{}] is barely determined by this log; fix one with --set",
            labels.join(", ")
        ));
    }
    let mut fit = FlightFit {
        params,
        names: config.fit.clone(),
        values: x[..n].to_vec(),
        std_error: se_all[..n].to_vec(),
        correlation,
        rms_vertical_speed: (w_sq / m as f64).sqrt(),
        samples_used: window.len(),
        samples_without_flight,
        dives_and_climbs: (dives, climbs),
        condition_number,
        adcp: None,
        unidentifiable_pairs,
        warnings,
        iterations: it1 + it2,
        per_segment,
        segment_params,
        segment_of_sample,
    };
    let speeds: Vec<f64> = flights.iter().map(|f| f.flight.speed).collect();
    fit.adcp = adcp_difference(log, &window, &speeds);
    Ok(fit)
}

fn coverage_warning(missing: &str, present: &str) -> String {
    format!(
        "the depth window has no {missing} (only {present}): the drag and the net buoyancy then enter w^2 nearly \
         as a ratio, separated only by differences of pump setting, density and pressure, so C_d0 and the mass \
         or volume may be poorly determined; read the standard errors and the correlation"
    )
}

/// Modelled minus ADCP speed over the `samples` that have an ADCP value (`None` without any),
/// sample `i` with the constants `params(i)`.
pub fn compare_adcp<'a>(
    log: &FlightLog,
    params: impl Fn(usize) -> &'a FlightParams,
    samples: &[usize],
) -> Option<AdcpComparison> {
    let speeds: Vec<f64> = samples.iter().map(|&i| steady_flight(params(i), &log.input(i)).speed).collect();
    adcp_difference(log, samples, &speeds)
}

/// Modelled (`speeds[k]` at `samples[k]`) minus ADCP speed over the samples with an ADCP value
/// (`None` without any).
pub fn adcp_difference(log: &FlightLog, samples: &[usize], speeds: &[f64]) -> Option<AdcpComparison> {
    let u = log.u_adcp_m_s.as_ref()?;
    let diffs: Vec<f64> = samples.iter().zip(speeds).filter_map(|(&i, s)| u[i].map(|v| s - v)).collect();
    if diffs.is_empty() {
        return None;
    }
    let k = diffs.len() as f64;
    Some(AdcpComparison {
        rms: (diffs.iter().map(|d| d * d).sum::<f64>() / k).sqrt(),
        bias: diffs.iter().sum::<f64>() / k,
        samples: diffs.len(),
    })
}
