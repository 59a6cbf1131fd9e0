//! `identify(model="slocum")`: the full Slocum model identified on a log (a CSV path or float64
//! columns with battery_position_m), the report of `glider identify --model slocum --json` plus
//! the per-sample trace as arrays and the fitted vehicle file.
use crate::flight::columns_log;
use crate::source::LogSource;
use crate::{Done, bad, detached, open_file, value, within};
use glider_flight::FlightLog;
use glider_flight::rigid::{
    Output, PerDiveReport, RigidConfig, RigidParam, RigidReport, SlocumVehicle, identify_rigid,
    identify_rigid_per_dive, trace_csv,
};
use lsq_solver::{FaerSvd, LagWindow, LeastSquares, NalgebraSvd};
use numpy::PyReadonlyArray1;
use pyo3::prelude::*;

/// The settings of one identification, as the Python side passes them.
#[derive(Debug, Clone, FromPyObject)]
#[pyo3(from_item_all)]
pub(crate) struct SlocumOptions {
    vehicle: Option<String>,
    estimate: Option<Vec<String>>,
    outputs: Option<Vec<String>>,
    noise: Option<Vec<f64>>,
    min_depth: f64,
    max_depth: f64,
    surface_depth: f64,
    rho0: f64,
    source: LogSource,
    trace_csv: bool,
    per: Option<String>,
    adcp: Option<String>,
    max_iterations: usize,
    lags: Option<usize>,
    solver: String,
}

fn run<S: LeastSquares + Sync>(
    log: &FlightLog,
    source: &str,
    vehicle: &SlocumVehicle,
    config: &RigidConfig,
    solver: &S,
    with_trace_csv: bool,
    per_dive: bool,
) -> Done<serde_json::Value> {
    let fit = identify_rigid(log, source, vehicle, config, solver).map_err(|e| within(source, e))?;
    let mut report = serde_json::to_value(RigidReport::new(&fit, log, source)).map_err(value)?;
    if per_dive {
        let dives = identify_rigid_per_dive(log, source, vehicle, config, solver).map_err(|e| within(source, e))?;
        report["per_dive"] = serde_json::to_value(PerDiveReport::new(&dives, source)).map_err(value)?;
    }
    let pick = |f: &dyn Fn(&[f64; 5]) -> f64| -> Vec<f64> {
        fit.flown.state.iter().map(|s| s.as_ref().map_or(f64::NAN, f)).collect()
    };
    let kin = |k: usize| -> Vec<f64> {
        (0..log.len()).map(|i| fit.flown.kinematics(i).map_or(f64::NAN, |x| [x.0, -x.1, x.2][k])).collect()
    };
    report["trace"] = serde_json::json!({
        "time_s": log.time_s, "pitch_observed_rad": log.pitch_rad, "pitch_model_rad": pick(&|y| y[3]),
        "depth_observed_m": log.hydrostatic_depth_m(fit.rho0),
        "depth_model_m": pick(&|y| y[4]), "speed_model_m_s": kin(0), "alpha_rad": kin(1), "w_model_m_s": kin(2),
    });
    report["fitted"] = serde_json::json!(fit.vehicle.to_toml_string());
    if with_trace_csv {
        report["trace_csv"] = serde_json::json!(trace_csv(&fit, log));
    }
    Ok(report)
}

/// Identifies the Slocum model on a log; returns the report, its `trace` and the `fitted`
/// vehicle file's text.
#[pyfunction]
#[pyo3(signature = (path, columns, options))]
pub(crate) fn identify_slocum(
    py: Python<'_>,
    path: Option<String>,
    columns: Option<Vec<(String, PyReadonlyArray1<'_, f64>)>>,
    options: SlocumOptions,
) -> PyResult<Py<PyAny>> {
    let given = columns.as_deref().map(columns_log);
    detached(py, move || {
        let (mut log, source, file_warnings) = options.source.log(path.as_deref(), given)?;
        if let Some(a) = &options.adcp {
            let series = glider_flight::read_adcp(std::path::Path::new(a)).map_err(|e| within("adcp", e))?;
            if log.join_adcp(&series) == 0 {
                return Err(bad(format!("adcp {a}: none of its times matches a sample of the log (within 1 ms)")));
            }
        }
        let vehicle = match &options.vehicle {
            Some(p) => open_file(p, SlocumVehicle::from_path)?,
            None => SlocumVehicle::comet(),
        };
        let estimate = match &options.estimate {
            Some(list) => list
                .iter()
                .map(|s| s.trim().parse::<RigidParam>().map_err(|e| within("estimate", e)))
                .collect::<Done<Vec<_>>>()?,
            None => RigidParam::DEFAULT.to_vec(),
        };
        let outputs = match &options.outputs {
            Some(list) => {
                list.iter().map(|s| s.parse::<Output>().map_err(|e| within("outputs", e))).collect::<Done<Vec<_>>>()?
            }
            None => RigidConfig::default().outputs,
        };
        let config = RigidConfig {
            estimate,
            window: (options.min_depth, options.max_depth),
            surface_m: options.surface_depth,
            rho0: options.rho0,
            outputs,
            noise: options.noise.clone(),
            max_iterations: options.max_iterations,
            lags: options.lags.map_or(LagWindow::Auto, LagWindow::Lags),
            ..RigidConfig::default()
        };
        let per_dive = match options.per.as_deref() {
            None => false,
            Some("dive") => true,
            Some(other) => {
                return Err(bad(format!("per {other:?}: expected \"dive\" (or None for the joint fit only)")));
            }
        };
        let mut report = match options.solver.as_str() {
            "faer" => run(&log, &source, &vehicle, &config, &FaerSvd::new(), options.trace_csv, per_dive),
            "nalgebra" => run(&log, &source, &vehicle, &config, &NalgebraSvd::new(), options.trace_csv, per_dive),
            other => Err(bad(format!("solver {other:?}: expected \"faer\" or \"nalgebra\""))),
        }?;
        // The files' warnings first (the command prints them on stderr before the fit's).
        if let Some(w) = report["warnings"].as_array_mut() {
            for (k, f) in file_warnings.into_iter().enumerate() {
                w.insert(k, serde_json::json!(f));
            }
        }
        Ok(report)
    })
}
