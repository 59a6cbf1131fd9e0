//! The Slocum binary files in Python: `dbd_info` (`glider dbd info --json`), `read_dbd`
//! (`glider dbd export`, with `sync` as `--sync`) and `flight_log` (`glider flight-log`), each
//! with the warnings the command prints on stderr (files left out, partial files).
use crate::{bad, detached, within};
use pyo3::prelude::*;
use serde_json::{Value, json};
use slocum_dbd::{Mission, ReadOptions};
use std::path::PathBuf;

fn options(cache_dir: Option<String>, skip_bad_files: bool, keep_initial: bool, nmea: bool) -> ReadOptions {
    ReadOptions {
        cache_dir: cache_dir.map(PathBuf::from),
        keep_initial_cycle: keep_initial,
        nmea_to_decimal: !nmea,
        skip_bad_files,
    }
}

fn paths(files: &[String]) -> Vec<PathBuf> {
    files.iter().map(PathBuf::from).collect()
}

/// `glider dbd info --json`, and the warnings.
#[pyfunction]
#[pyo3(signature = (files, cache_dir, skip_bad_files, keep_initial, nmea))]
pub(crate) fn dbd_info(
    py: Python<'_>,
    files: Vec<String>,
    cache_dir: Option<String>,
    skip_bad_files: bool,
    keep_initial: bool,
    nmea: bool,
) -> PyResult<Py<PyAny>> {
    detached(py, move || {
        let r = slocum_dbd::info(&paths(&files), &options(cache_dir, skip_bad_files, keep_initial, nmea))
            .map_err(|e| within("dbd", e))?;
        let warnings: Vec<String> =
            r.skipped.iter().map(|e| format!("left out: {e}")).chain(r.warnings.iter().cloned()).collect();
        Ok(json!({"report": r.to_json(), "warnings": warnings}))
    })
}

/// `glider dbd export`: `time_s` and one column per sensor (null where a cycle did not update
/// it), or with `sync` the base sensor's times and the others interpolated onto them.
#[pyfunction]
#[pyo3(signature = (files, sensors, cache_dir, sync, skip_bad_files, keep_initial, nmea))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn read_dbd(
    py: Python<'_>,
    files: Vec<String>,
    sensors: Option<Vec<String>>,
    cache_dir: Option<String>,
    sync: Option<String>,
    skip_bad_files: bool,
    keep_initial: bool,
    nmea: bool,
) -> PyResult<Py<PyAny>> {
    detached(py, move || {
        let mut m = Mission::open(&paths(&files), options(cache_dir, skip_bad_files, keep_initial, nmea))
            .map_err(|e| within("dbd", e))?;
        let names: Vec<String> = match sensors {
            Some(list) => list.iter().map(|s| s.trim().to_string()).collect(),
            None => every_sensor(&m),
        };
        if names.is_empty() {
            return Err(bad("sensors: give at least one sensor name".into()));
        }
        if let Some(n) = names.iter().enumerate().find_map(|(i, n)| names[..i].contains(n).then_some(n)) {
            return Err(bad(format!("sensors: {n} is listed twice")));
        }
        let refs: Vec<&str> = names.iter().map(String::as_str).collect();
        let mut columns = serde_json::Map::new();
        match &sync {
            None => {
                let rows = m.rows(&refs).map_err(|e| within("dbd", e))?;
                columns.insert("time_s".into(), json!(rows.time));
                for (i, n) in names.iter().enumerate() {
                    let col: Vec<Option<f64>> =
                        (0..rows.time.len()).map(|r| rows.cells[r * names.len() + i].filter(|v| !v.is_nan())).collect();
                    columns.insert(n.clone(), json!(col));
                }
            }
            Some(s) => {
                let others: Vec<&str> = refs.iter().copied().filter(|n| n != s).collect();
                let (base, cols) = m.sync(s, &others).map_err(|e| within(&format!("sync {s}"), e))?;
                columns.insert("time_s".into(), json!(base.time));
                columns.insert(s.clone(), json!(base.value));
                for (n, c) in others.iter().zip(cols) {
                    columns.insert(n.to_string(), json!(c));
                }
            }
        }
        Ok(
            json!({"columns": Value::Object(columns), "order": column_order(&names, sync.as_deref()), "warnings": warnings(&m)}),
        )
    })
}

/// The columns in the command's order (`time_s`, then the base sensor with `sync`).
fn column_order(names: &[String], sync: Option<&str>) -> Vec<String> {
    let mut out = vec!["time_s".to_string()];
    match sync {
        None => out.extend(names.iter().cloned()),
        Some(s) => {
            out.push(s.to_string());
            out.extend(names.iter().filter(|n| n.as_str() != s).cloned());
        }
    }
    out
}

/// Every sensor the files write, flight files' first, in list order.
fn every_sensor(m: &Mission) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for f in m.files() {
        for &i in &f.sensors.cycle {
            let name = &f.sensors.sensors[i].name;
            if !out.contains(name) {
                out.push(name.clone());
            }
        }
    }
    out
}

fn warnings(m: &Mission) -> Vec<String> {
    m.skipped().iter().map(|e| format!("left out: {e}")).chain(m.warnings()).collect()
}

/// `glider flight-log`: the log's columns (battery_position_m when the files log it).
#[pyfunction]
#[pyo3(signature = (files, cache_dir, lon, lat, pitch_scale, pitch_offset, engine, skip_bad_files, keep_initial))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn flight_log(
    py: Python<'_>,
    files: Vec<String>,
    cache_dir: Option<String>,
    lon: f64,
    lat: f64,
    pitch_scale: f64,
    pitch_offset: f64,
    engine: Option<String>,
    skip_bad_files: bool,
    keep_initial: bool,
) -> PyResult<Py<PyAny>> {
    detached(py, move || {
        let mut o = slocum_log::LogOptions::at(lon, lat);
        o.read = options(cache_dir, skip_bad_files, keep_initial, false);
        o.pitch_scale = pitch_scale;
        o.pitch_offset = pitch_offset;
        o.engine = engine;
        let t = slocum_log::build_log(&paths(&files), &o).map_err(|e| within("flight log", e))?;
        let mut columns = serde_json::Map::new();
        columns.insert("time_s".into(), json!(t.time_s));
        columns.insert("pressure_bar".into(), json!(t.pressure_bar));
        columns.insert("pitch_rad".into(), json!(t.pitch_rad));
        columns.insert("buoyancy_change_cc".into(), json!(t.buoyancy_change_cc));
        columns.insert("density_kg_m3".into(), json!(t.density_kg_m3));
        let mut order = vec!["time_s", "pressure_bar", "pitch_rad", "buoyancy_change_cc", "density_kg_m3"];
        if let Some(b) = &t.battery_position_m {
            columns.insert("battery_position_m".into(), json!(b));
            order.push("battery_position_m");
        }
        let warnings: Vec<String> =
            t.skipped_files.iter().map(|e| format!("left out: {e}")).chain(t.warnings()).collect();
        Ok(json!({
            "columns": Value::Object(columns),
            "order": order,
            "engine": t.engine,
            "dropped_no_timestamp": t.dropped_no_timestamp,
            "dropped_bad_time": t.dropped_bad_time,
            "files": t.files.len(),
            "warnings": warnings,
        }))
    })
}
