//! The identification of the full Slocum model as `glider identify --model slocum --json`
//! reports it, its per-sample trace, and the comparison of its pitch with the static relation
//! of gliderflight's `glidertrim` on the same samples.
use super::equations::{THETA, Z};
use super::fit::RigidFit;
use crate::log::FlightLog;
use crate::static_pitch::{StaticPitch, fit_static_pitch};
use crate::{FitConfig, calibrate};
use lsq_solver::NalgebraSvd;
use serde::Serialize;

/// Pitch magnitude above which samples enter the pitch comparison (glidertrim's 11 deg).
pub const STATIC_MIN_PITCH_DEG: f64 = 11.0;

/// The header of the trace CSV.
pub const RIGID_TRACE_HEADER: &str = "time_s,pitch_observed_rad,pitch_model_rad,depth_observed_m,depth_model_m,speed_model_m_s,alpha_rad,w_model_m_s,w_water_m_s";

/// One estimate as reported.
#[derive(Debug, Clone, Serialize)]
pub struct EstimateReport {
    /// Name.
    pub name: &'static str,
    /// Unit.
    pub unit: &'static str,
    /// Starting value.
    pub initial: f64,
    /// Estimate.
    pub estimate: f64,
    /// Conventional standard error.
    pub std_error: f64,
    /// Standard error corrected for colored residuals.
    pub std_error_corrected: f64,
}

/// One output's misfit as reported.
#[derive(Debug, Clone, Serialize)]
pub struct OutputReport {
    /// pitch, depth or speed.
    pub name: &'static str,
    /// Its unit.
    pub unit: &'static str,
    /// Samples fitted.
    pub samples: usize,
    /// rms of observed - model.
    pub rms: f64,
    /// Noise standard deviation of the weights.
    pub noise: f64,
}

/// The model's pitch against the static relation on the same samples.
#[derive(Debug, Clone, Serialize)]
pub struct PitchComparison {
    /// Samples: flown, |pitch| above the threshold.
    pub samples: usize,
    /// rms of the model's pitch (deg).
    pub model_rms_deg: f64,
    /// rms of the static relation fitted on these samples (deg).
    pub static_rms_deg: f64,
    /// The static relation's coefficients T1 (1/m^3), T2 (1/m), T3.
    pub static_coefficients: Vec<f64>,
    /// The same within the fit's depth window: samples.
    pub window_samples: usize,
    /// The model's rms in the window (deg).
    pub window_model_rms_deg: f64,
    /// The static relation's rms in the window (deg).
    pub window_static_rms_deg: f64,
}

/// The modelled speed against the ADCP.
#[derive(Debug, Clone, Serialize)]
pub struct SpeedComparison {
    /// Window samples with an ADCP speed.
    pub samples: usize,
    /// rms of U_model - U_adcp (m/s).
    pub rms_m_s: f64,
    /// Mean of U_model - U_adcp (m/s).
    pub mean_m_s: f64,
}

/// The whole report.
#[derive(Debug, Clone, Serialize)]
pub struct RigidReport {
    /// "slocum".
    pub model: &'static str,
    /// The log's name.
    pub source: String,
    /// Samples in the log.
    pub samples: usize,
    /// Depth window (m; pressure in dbar).
    pub window_m: [f64; 2],
    /// Reference density of the observed depth p / (rho0 g) (kg/m^3).
    pub rho0_kg_m3: f64,
    /// Stretches flown.
    pub stretches: usize,
    /// Samples flown.
    pub flown_samples: usize,
    /// Estimates.
    pub estimates: Vec<EstimateReport>,
    /// Correlations (corrected covariance), row by row in the order of `estimates`.
    pub correlation: Vec<Vec<f64>>,
    /// Misfit per fitted output.
    pub outputs: Vec<OutputReport>,
    /// Pitch against the static relation.
    pub pitch_comparison: Option<PitchComparison>,
    /// Speed against the ADCP (when the log has it).
    pub adcp: Option<SpeedComparison>,
    /// Levenberg-Marquardt trials.
    pub iterations: usize,
    /// Noise rounds.
    pub rounds: usize,
    /// The added masses used (kg, kg, kg m^2) and their source.
    pub added_masses: [f64; 3],
    /// "vehicle file" or "Lamb's spheroid of the hull".
    pub added_mass_source: &'static str,
    /// C_d0 of the steady model on the same log and window (C_d0 and m_g fitted, a_h = 3.8,
    /// C_d1 = 10.5, rho0 = 1004: the published comet settings), for comparison; `None` if it
    /// does not fit.
    pub steady_cd0: Option<f64>,
    /// Notes.
    pub warnings: Vec<String>,
}

fn rms(v: impl Iterator<Item = f64>) -> (f64, usize) {
    let (s, n) = v.fold((0.0, 0usize), |(s, n), x| (s + x * x, n + 1));
    ((s / n.max(1) as f64).sqrt(), n)
}

/// The comparison of the model's pitch with the static relation fitted on the flown samples
/// of `log` with |pitch| above 11 deg; `None` if the relation cannot be fitted.
pub fn compare_pitch(fit: &RigidFit, log: &FlightLog) -> Option<PitchComparison> {
    let battery = log.battery_position_m.as_ref()?;
    let threshold = STATIC_MIN_PITCH_DEG.to_radians();
    let flown: Vec<usize> =
        (0..log.len()).filter(|&i| fit.flown.state[i].is_some() && log.pitch_rad[i].abs() > threshold).collect();
    let pick = |v: &[f64]| flown.iter().map(|&i| v[i]).collect::<Vec<f64>>();
    let vb: Vec<f64> = log.buoyancy_change_cc.iter().map(|c| c * 1e-6).collect();
    let relation: StaticPitch = fit_static_pitch(
        &pick(&log.pitch_rad),
        &pick(&vb),
        &pick(battery),
        &pick(&log.pressure_bar),
        threshold,
        false,
    )?;
    let model = |i: usize| fit.flown.state[i].map_or(f64::NAN, |y| y[THETA]);
    let stat = |i: usize| relation.pitch(vb[i], battery[i], log.pressure_bar[i]);
    let (lo, hi) = fit.window;
    let in_window: Vec<usize> = flown.iter().copied().filter(|&i| (lo..=hi).contains(&log.depth_m(i))).collect();
    let (model_rms, n) = rms(flown.iter().map(|&i| model(i) - log.pitch_rad[i]));
    let (window_model, wn) = rms(in_window.iter().map(|&i| model(i) - log.pitch_rad[i]));
    let (window_static, _) = rms(in_window.iter().map(|&i| stat(i) - log.pitch_rad[i]));
    Some(PitchComparison {
        samples: n,
        model_rms_deg: model_rms.to_degrees(),
        static_rms_deg: relation.rms_rad.to_degrees(),
        static_coefficients: relation.coefficients.clone(),
        window_samples: wn,
        window_model_rms_deg: window_model.to_degrees(),
        window_static_rms_deg: window_static.to_degrees(),
    })
}

/// The modelled speed against the ADCP at the window samples that have one.
pub fn compare_speed(fit: &RigidFit, log: &FlightLog) -> Option<SpeedComparison> {
    let u = log.u_adcp_m_s.as_ref()?;
    let (lo, hi) = fit.window;
    let d: Vec<f64> = (0..log.len())
        .filter(|&i| (lo..=hi).contains(&log.depth_m(i)))
        .filter_map(|i| Some(fit.flown.kinematics(i)?.0 - u[i]?))
        .collect();
    let (r, n) = rms(d.iter().copied());
    (n > 0).then(|| SpeedComparison { samples: n, rms_m_s: r, mean_m_s: d.iter().sum::<f64>() / n as f64 })
}

/// The steady model's C_d0 on `log` in `window` (see [`RigidReport::steady_cd0`]).
fn steady_cd0(log: &FlightLog, (min_depth, max_depth): (f64, f64), rho0: f64) -> Option<f64> {
    let c = FitConfig { min_depth, max_depth, rho0, ..FitConfig::comet_reference() };
    calibrate(log, &c, &NalgebraSvd::new()).ok().map(|f| f.params.cd0)
}

impl RigidReport {
    /// The report of `fit` on `log` (named `source`).
    pub fn new(fit: &RigidFit, log: &FlightLog, source: &str) -> Self {
        let p = fit.estimates.len();
        Self {
            model: "slocum",
            source: source.into(),
            samples: log.len(),
            window_m: [fit.window.0, fit.window.1],
            rho0_kg_m3: fit.rho0,
            stretches: fit.plan.stretches.len() - fit.flown.untrimmed.len(),
            flown_samples: fit.flown.state.iter().filter(|s| s.is_some()).count(),
            estimates: fit
                .estimates
                .iter()
                .map(|e| EstimateReport {
                    name: e.param.name(),
                    unit: e.param.unit(),
                    initial: e.initial,
                    estimate: e.value,
                    std_error: e.std_error,
                    std_error_corrected: e.std_error_corrected,
                })
                .collect(),
            correlation: (0..p).map(|a| (0..p).map(|b| fit.correlation[(a, b)]).collect()).collect(),
            outputs: fit
                .misfit
                .iter()
                .map(|m| OutputReport {
                    name: m.output.name(),
                    unit: m.output.unit(),
                    samples: m.samples,
                    rms: m.rms,
                    noise: m.noise,
                })
                .collect(),
            pitch_comparison: compare_pitch(fit, log),
            adcp: compare_speed(fit, log),
            iterations: fit.iterations,
            rounds: fit.rounds,
            added_masses: [fit.vehicle.added.axial, fit.vehicle.added.normal, fit.vehicle.added.pitch],
            added_mass_source: match fit.vehicle.added.source {
                super::AddedSource::File => "vehicle file",
                super::AddedSource::LambSpheroid => "Lamb's spheroid of the hull",
            },
            steady_cd0: steady_cd0(log, fit.window, fit.rho0),
            warnings: fit.warnings.clone(),
        }
    }
}

/// The per-sample trace as CSV ([`RIGID_TRACE_HEADER`]): every sample of the log, the model's
/// cells empty where it does not fly (at the surface). alpha has gliderflight's sign (that of
/// the pitch); w is positive up; the observed w is the central difference of the depth
/// (pressure in dbar taken as metres, as the depth output), w_water = w_observed - w_model.
pub fn trace_csv(fit: &RigidFit, log: &FlightLog) -> String {
    let n = log.len();
    let depth = log.hydrostatic_depth_m(fit.rho0);
    let mut s = String::with_capacity(n * 160);
    s.push_str(RIGID_TRACE_HEADER);
    s.push('\n');
    for i in 0..n {
        let (a, b) = (i.saturating_sub(1), (i + 1).min(n - 1));
        let dt = log.time_s[b] - log.time_s[a];
        let w_obs = if dt > 0.0 { -(depth[b] - depth[a]) / dt } else { f64::NAN };
        s.push_str(&format!("{},{},", log.time_s[i], log.pitch_rad[i]));
        match (fit.flown.state[i], fit.flown.kinematics(i)) {
            (Some(y), Some((u, alpha, w))) => s.push_str(&format!(
                "{},{},{},{},{},{},{}\n",
                y[THETA],
                depth[i],
                y[Z],
                u,
                -alpha,
                w,
                if w_obs.is_finite() { format!("{}", w_obs - w) } else { String::new() }
            )),
            _ => s.push_str(&format!(",{},,,,,\n", depth[i])),
        }
    }
    s
}
