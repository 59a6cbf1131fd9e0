//! `design`: the optimal input by dynamic programming and gradient refinement, and the
//! conventional baseline (`glider design`), with the configuration file's keys overridable.
use crate::run::{initial_state_of, sensors};
use crate::vehicle::VehicleData;
use crate::{Done, bad, detached, read_file, to_json, value, within};
use dp_optimizer::{DesignConfig, DesignReport, Observation, design_observed};
use glider_model::Parameter;
use pyo3::prelude::*;
use sensitivity::OutputSet;
use serde_json::Value;

/// Reads a design configuration file: its text and its name.
pub(crate) fn config_from_path(path: &str) -> Done<(String, String)> {
    let (_, text) = read_file(path, DesignConfig::from_path)?;
    Ok((text, path.to_string()))
}

/// The configuration: the file's text (or none: the defaults) with `overrides` ({section:
/// {key: value}}, JSON) in place of its keys, validated as a file would be.
fn config(text: Option<(String, String)>, overrides: &str) -> Done<DesignConfig> {
    let (text, source) = text.unwrap_or_else(|| (String::new(), "<design defaults>".into()));
    let mut table: toml::Table = text.parse().map_err(|e| bad(format!("{source}: {e}")))?;
    let extra: toml::Table = serde_json::from_str(overrides).map_err(value)?;
    for (section, keys) in extra {
        let Some(keys) = keys.as_table() else {
            return Err(bad(format!(
                "{section}: an override section takes a dict of keys, e.g. search={{\"beam_width\": 8}}"
            )));
        };
        let entry = table.entry(section.clone()).or_insert_with(|| toml::Value::Table(toml::Table::new()));
        let Some(target) = entry.as_table_mut() else {
            return Err(bad(format!("{source}: {section} is not a section")));
        };
        target.extend(keys.clone());
    }
    let merged = toml::to_string(&table).map_err(value)?;
    DesignConfig::from_toml_str(&merged, &source).map_err(value)
}

/// Designs the optimal input and the conventional baseline for the sampled `outputs` (comma
/// separated; `noise` one standard deviation each, default omega2, v1, v3 with the
/// configuration's noise), the initial state `known`, `trim` or `estimate`, the known depth at
/// t = 0 (m) and the `estimate`d parameters (default the six K's); the report of `glider
/// design --json` (without its timings).
#[pyfunction]
#[pyo3(signature = (vehicle, config_file, overrides, outputs, noise, initial_state, initial_depth, estimate))]
pub(crate) fn design(
    py: Python<'_>,
    vehicle: VehicleData,
    config_file: Option<(String, String)>,
    overrides: String,
    outputs: String,
    noise: Option<Vec<f64>>,
    initial_state: String,
    initial_depth: Option<f64>,
    estimate: Vec<String>,
) -> PyResult<Py<PyAny>> {
    detached(py, move || {
        let file = vehicle.file;
        let cfg = config(config_file, &overrides)?;
        let set: OutputSet = outputs.parse().map_err(|e| within(&format!("outputs {outputs}"), e))?;
        let sensors = if set.is_report() && noise.is_none() { None } else { Some(sensors(&outputs, noise)?) };
        if let Some(d) = initial_depth.filter(|d| !d.is_finite()) {
            return Err(bad(format!("initial_depth {d}: must be a finite depth in m")));
        }
        let parameters = estimate
            .iter()
            .map(|s| s.trim().parse::<Parameter>().map_err(|e| within("estimate", e)))
            .collect::<Done<Vec<_>>>()?;
        let obs = Observation {
            sensors,
            initial: initial_state_of(&initial_state)?,
            initial_depth,
            parameters: Some(parameters),
        };
        let (opt, conv) = design_observed(&file, &cfg, &obs, &|_, _| {}).map_err(value)?;
        let mut report = to_json(&DesignReport::new(&cfg, &obs, &opt, &conv))?;
        // The schedules also as CSV text, for the Python Schedule objects.
        report["optimal"]["schedule_csv"] = Value::String(opt.schedule.to_csv_string());
        report["conventional"]["schedule_csv"] = Value::String(conv.schedule.to_csv_string());
        Ok(report)
    })
}

/// Reads a design configuration file (checked): its text and its name.
#[pyfunction]
pub(crate) fn design_config_from_path(path: &str) -> PyResult<(String, String)> {
    Ok(config_from_path(path)?)
}
