//! `flight_fit`: the flight-model calibration of a glider log (Merckelbach et al. 2019; the
//! steady or the forced dynamic model), the report of `glider flight-fit --json` plus the model
//! along the whole log.
use crate::source::LogSource;
use crate::{Done, bad, detached, value, within};
use glider_flight::profiles::{ProfileRule, Split};
use glider_flight::{
    ChoiceError, DynamicSettings, FitConfig, FlightLog, FlightParam, FlightParams, FlightReport, FlightTrace, KForm,
    SlocumFlight, calibrate_segments_with, calibrate_with,
};
use lsq_solver::NalgebraSvd;
use numpy::PyReadonlyArray1;
use pyo3::prelude::*;

/// A per-segment fit's settings (`--per`, `--per-param`, the profile rule's thresholds).
#[derive(Debug, Clone, FromPyObject)]
#[pyo3(from_item_all)]
pub(crate) struct PerOptions {
    per: Option<String>,
    per_param: String,
    profile_hysteresis: Option<f64>,
    profile_min_range: Option<f64>,
    profile_min_duration: Option<f64>,
}

impl PerOptions {
    /// The split, `None` for one fit of the whole log; the rule's thresholds checked as the
    /// command checks them.
    fn split(&self) -> Done<Option<Split>> {
        let d = ProfileRule::default();
        let check = |name: &str, v: f64, ok: bool, range: &str| {
            if v.is_finite() && ok { Ok(v) } else { Err(bad(format!("{name} {v}: must be {range}"))) }
        };
        let h = self.profile_hysteresis.unwrap_or(d.hysteresis_m);
        let r = self.profile_min_range.unwrap_or(d.min_range_m);
        let t = self.profile_min_duration.unwrap_or(d.min_duration_s);
        let rule = ProfileRule {
            hysteresis_m: check("profile_hysteresis", h, h > 0.0, "> 0 m")?,
            min_range_m: check("profile_min_range", r, r >= 0.0, ">= 0 m")?,
            min_duration_s: check("profile_min_duration", t, t >= 0.0, ">= 0 s")?,
        };
        self.per.as_deref().map(|text| Split::parse(text, rule).map_err(|e| bad(format!("per {e}")))).transpose()
    }
}

/// `name = value` pairs applied to `p` (see `glider flight-fit --help`): `set` may not name a
/// fitted constant.
fn assignments(what: &str, items: &[(String, f64)], fit: &[FlightParam], p: &mut FlightParams) -> Done<()> {
    for (name, v) in items {
        let q: FlightParam = name.trim().parse().map_err(|e| within(what, e))?;
        if what == "set" && fit.contains(&q) {
            let n = q.name();
            return Err(bad(format!("set {n}: {n} is fitted (fit); give its starting value with initial")));
        }
        p.set(q, *v).map_err(|e| within(what, e))?;
    }
    Ok(())
}

/// The log of named float64 columns (contiguous: the Python side makes them so), read in
/// place by [`FlightLog::from_columns`]: no copy through Python lists or text.
pub(crate) fn columns_log(columns: &[(String, PyReadonlyArray1<'_, f64>)]) -> Done<FlightLog> {
    let slices = columns
        .iter()
        .map(|(name, a)| {
            a.as_slice().map(|s| (name.as_str(), s)).map_err(|e| bad(format!("data: column `{name}`: {e}")))
        })
        .collect::<Done<Vec<_>>>()?;
    FlightLog::from_columns(&slices, "data").map_err(value)
}

/// Calibrates the flight model on a log (a CSV path or float64 columns) and returns the report
/// with the model along the log (`trace`: time_s, w_observed, w_model, speed, in_window).
#[pyfunction]
#[pyo3(signature = (path, columns, fit, min_depth, max_depth, rho0, set, initial, adcp_weight, max_iterations, model, k1, k2, dt, surface_depth, source, per))]
pub(crate) fn flight_fit(
    py: Python<'_>,
    path: Option<String>,
    columns: Option<Vec<(String, PyReadonlyArray1<'_, f64>)>>,
    fit: Vec<String>,
    min_depth: f64,
    max_depth: f64,
    rho0: f64,
    set: Vec<(String, f64)>,
    initial: Vec<(String, f64)>,
    adcp_weight: Option<f64>,
    max_iterations: usize,
    model: String,
    k1: Option<f64>,
    k2: Option<f64>,
    dt: Option<f64>,
    surface_depth: Option<f64>,
    source: LogSource,
    per: PerOptions,
) -> PyResult<Py<PyAny>> {
    // The arrays are read while the interpreter is attached (no Python thread can change them
    // meanwhile); the fit runs detached.
    let given = columns.as_deref().map(columns_log);
    detached(py, move || {
        let model =
            SlocumFlight::choose(&model, DynamicSettings { k1, k2, dt, surface_depth }).map_err(|e| match e {
                ChoiceError::Unknown(m) => bad(format!("model {m:?}: expected \"steady\" or \"dynamic\"")),
                ChoiceError::SteadySetting(s) => {
                    bad(format!("{s} is a setting of the dynamic model: add model=\"dynamic\""))
                }
                ChoiceError::Invalid(e) => value(e),
            })?;
        let (log, source, file_warnings) = source.log(path.as_deref(), given)?;
        let split = per.split()?;
        let per_param: FlightParam = per.per_param.trim().parse().map_err(|e| within("per_param", e))?;
        let fit: Vec<FlightParam> =
            fit.iter().map(|s| s.trim().parse::<FlightParam>().map_err(|e| within("fit", e))).collect::<Done<_>>()?;
        if let Some(q) = fit.iter().enumerate().find_map(|(i, q)| fit[..i].contains(q).then_some(q)) {
            return Err(bad(format!("fit: {} is listed twice", q.name())));
        }
        let mut start = FlightParams::default();
        assignments("set", &set, &fit, &mut start)?;
        assignments("initial", &initial, &fit, &mut start)?;
        if split.is_some() {
            if !matches!(per_param, FlightParam::Vg | FlightParam::Mg) {
                return Err(bad(format!("per_param {per_param}: only vg or mg can be fitted per segment")));
            }
            if fit.contains(&per_param) {
                return Err(bad(format!("per_param {per_param} is fitted per segment: remove it from fit")));
            }
        }
        let config = FitConfig { fit, initial: start, min_depth, max_depth, rho0, adcp_weight, max_iterations };
        let mut profiles = None;
        let result = match &split {
            None => calibrate_with(&model, &log, &config, &NalgebraSvd::new()),
            Some(s) => {
                let (segments, found) = s.segments(&log);
                if let (Some((dives, climbs)), Split::Profile(rule)) = (found, s) {
                    profiles = Some(serde_json::json!({
                        "dives": dives, "climbs": climbs,
                        "rule": { "hysteresis_m": rule.hysteresis_m, "min_range_m": rule.min_range_m, "min_duration_s": rule.min_duration_s },
                    }));
                }
                calibrate_segments_with(&model, &log, &config, per_param, &segments, &NalgebraSvd::new())
            }
        }
        .map_err(|e| within(&source, e))?;
        let k = KForm::from_params(&result.params, rho0);
        let mut report = serde_json::to_value(FlightReport::new(&result, &k)).map_err(value)?;
        if let Some(p) = profiles {
            report["profiles"] = p;
        }
        report["file_warnings"] = serde_json::json!(file_warnings);
        let (sets, set_of) = result.sets(log.len());
        let tr = FlightTrace::flown(&model, &log, (&sets, &set_of), rho0, (min_depth, max_depth))
            .map_err(|e| within(&source, e))?;
        report["trace"] = serde_json::json!({
            "time_s": tr.time_s, "w_observed": tr.w_observed, "w_model": tr.w_model,
            "speed": tr.speed, "in_window": tr.in_window, "pitch": tr.pitch, "alpha": tr.alpha,
            "horizontal_speed": tr.horizontal_speed,
        });
        Ok(report)
    })
}
