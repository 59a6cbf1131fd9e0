//! `flight_fit`: the flight-model calibration of a glider log (Merckelbach et al. 2019; the
//! steady or the forced dynamic model), the report of `glider flight-fit --json` plus the model
//! along the whole log.
use crate::{Done, bad, detached, read_file, value, within};
use glider_flight::{
    ChoiceError, DynamicSettings, FitConfig, FlightLog, FlightParam, FlightParams, FlightReport, FlightTrace, KForm,
    SlocumFlight, calibrate_with,
};
use lsq_solver::NalgebraSvd;
use numpy::PyReadonlyArray1;
use pyo3::prelude::*;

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
#[pyo3(signature = (path, columns, fit, min_depth, max_depth, rho0, set, initial, adcp_weight, max_iterations, model, k1, k2, dt, surface_depth))]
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
        let (log, source) = match (&path, given) {
            (Some(p), None) => (read_file(p, FlightLog::from_path)?.0, p.clone()),
            (None, Some(log)) => (log?, "data".to_string()),
            _ => return Err(bad("give the log as a path or as columns".into())),
        };
        let fit: Vec<FlightParam> =
            fit.iter().map(|s| s.trim().parse::<FlightParam>().map_err(|e| within("fit", e))).collect::<Done<_>>()?;
        if let Some(q) = fit.iter().enumerate().find_map(|(i, q)| fit[..i].contains(q).then_some(q)) {
            return Err(bad(format!("fit: {} is listed twice", q.name())));
        }
        let mut start = FlightParams::default();
        assignments("set", &set, &fit, &mut start)?;
        assignments("initial", &initial, &fit, &mut start)?;
        let config = FitConfig { fit, initial: start, min_depth, max_depth, rho0, adcp_weight, max_iterations };
        let result = calibrate_with(&model, &log, &config, &NalgebraSvd::new()).map_err(|e| within(&source, e))?;
        let k = KForm::from_params(&result.params, rho0);
        let mut report = serde_json::to_value(FlightReport::new(&result, &k)).map_err(value)?;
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
