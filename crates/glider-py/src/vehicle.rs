//! The vehicle file and the input schedule as the Python classes hold them: the file's text
//! and the name messages give it, validated by the library readers on every use.
use crate::{Done, bad, read_file, to_json, to_py, value};
use ballast_actuator::Schedule;
use glider_model::VehicleFile;
use pyo3::prelude::*;
use std::cell::RefCell;

/// A vehicle as Python holds it: the validated vehicle file, parsed once when the Python
/// `Vehicle` is made (or changed), passed to every call without being read again.
#[pyclass(frozen, from_py_object, module = "glider_toolkit._native")]
#[derive(Debug, Clone)]
pub(crate) struct VehicleData {
    /// The vehicle file.
    pub(crate) file: VehicleFile,
}

#[pymethods]
impl VehicleData {
    /// Parses and validates TOML text; `source` names it in messages.
    #[new]
    fn new(text: &str, source: &str) -> PyResult<Self> {
        Ok(Self { file: VehicleFile::from_toml_str(text, source).map_err(value)? })
    }

    /// The sections (`vehicle`, `hydrodynamics`, `ballast`, `six_dof`) as dicts.
    fn sections(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        Ok(to_py(py, &to_json(&self.file)?)?.unbind())
    }
}
/// A schedule as Python holds it: (CSV text, source name).
pub(crate) type ScheduleText = (String, String);

thread_local! {
    // The last schedule each thread parsed: a loop over calls with the same schedule (a
    // benchmark, a sweep of durations) parses it once.
    static LAST_SCHEDULE: RefCell<Option<(ScheduleText, u64, Schedule)>> = const { RefCell::new(None) };
}

/// Parses and validates a vehicle's TOML text.
fn parse(text: &str, source: &str) -> Done<VehicleFile> {
    VehicleFile::from_toml_str(text, source).map_err(value)
}

/// Parses a schedule and checks its commands against the engine capacity (kg).
pub(crate) fn load_schedule(s: &ScheduleText, capacity: f64) -> Done<Schedule> {
    LAST_SCHEDULE.with(|last| {
        if let Some((key, cap, sched)) = &*last.borrow()
            && key == s
            && *cap == capacity.to_bits()
        {
            return Ok(sched.clone());
        }
        let sched = Schedule::from_csv_str(&s.0, capacity, &s.1).map_err(value)?;
        *last.borrow_mut() = Some((s.clone(), capacity.to_bits(), sched.clone()));
        Ok(sched)
    })
}

/// Reads and validates a vehicle file: its text and its name.
#[pyfunction]
pub(crate) fn vehicle_from_path(path: &str) -> PyResult<(String, String)> {
    let (_, text) = read_file(path, VehicleFile::from_path)?;
    Ok((text, path.to_string()))
}

/// The report's glider: its canonical text and its name.
#[pyfunction]
pub(crate) fn vehicle_report() -> (String, String) {
    let f = VehicleFile::report();
    (f.to_toml_string(), f.source)
}

/// The canonical TOML text of a vehicle (every key, in the documented order).
#[pyfunction]
pub(crate) fn vehicle_canonical(text: &str, source: &str) -> PyResult<String> {
    Ok(parse(text, source)?.to_toml_string())
}

/// The vehicle with the parameter `name` (a key of any section) set to `value`, validated as a
/// file would be; returns the new canonical text.
#[pyfunction]
pub(crate) fn vehicle_set(text: &str, source: &str, name: &str, value: f64) -> PyResult<String> {
    let file = parse(text, source)?;
    let mut table = toml::Table::try_from(&file).map_err(crate::value)?;
    let section = ["vehicle", "hydrodynamics", "ballast", "six_dof"]
        .into_iter()
        .find(|s| table.get(*s).and_then(|t| t.as_table()).is_some_and(|t| t.contains_key(name)));
    let Some(section) = section.and_then(|s| table.get_mut(s)).and_then(|t| t.as_table_mut()) else {
        return Err(bad(format!(
            "{source}: no parameter `{name}` (the keys of [vehicle], [hydrodynamics], [ballast] and [six_dof] are)"
        ))
        .into());
    };
    section.insert(name.to_string(), toml::Value::Float(value));
    let new = toml::to_string(&table).map_err(crate::value)?;
    Ok(parse(&new, source)?.to_toml_string())
}

/// Reads a schedule file (commands checked against the capacity when the schedule is used
/// with a vehicle): its text and its name.
#[pyfunction]
pub(crate) fn schedule_from_path(path: &str) -> PyResult<ScheduleText> {
    let (_, text) = read_file(path, |p| Schedule::from_csv_path(p, f64::INFINITY))?;
    Ok((text, path.to_string()))
}

/// The stages of a schedule as columns `t_start_s, fore_cmd_kg, aft_cmd_kg,
/// max_rate_kg_per_s` (commands checked against `capacity` (kg), when given).
#[pyfunction]
#[pyo3(signature = (text, source, capacity=None))]
pub(crate) fn schedule_rows(py: Python<'_>, text: &str, source: &str, capacity: Option<f64>) -> PyResult<Py<PyAny>> {
    let s = load_schedule(&(text.into(), source.into()), capacity.unwrap_or(f64::INFINITY))?;
    Ok(to_py(py, &schedule_json(&s))?.unbind())
}

/// A schedule as JSON columns.
pub(crate) fn schedule_json(s: &Schedule) -> serde_json::Value {
    let col = |f: fn(&ballast_actuator::Stage) -> f64| s.stages().iter().map(f).collect::<Vec<_>>();
    serde_json::json!({
        "t_start_s": col(|st| st.t_start),
        "fore_cmd_kg": col(|st| st.fore_cmd),
        "aft_cmd_kg": col(|st| st.aft_cmd),
        "max_rate_kg_per_s": col(|st| st.max_rate),
    })
}
