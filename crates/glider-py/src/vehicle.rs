//! The vehicle file and the input schedule as the Python classes hold them: the library types,
//! parsed and validated once when the Python object is made ([`VehicleData`],
//! [`ScheduleData`]), passed to every call without being read again.
use crate::{Done, bad, read_file, to_json, to_py, value};
use ballast_actuator::Schedule;
use glider_model::VehicleFile;
use pyo3::prelude::*;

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
/// A schedule as Python holds it: the validated stages (commands checked against an engine
/// capacity when the schedule is used with a vehicle) and its name (the Python `Schedule`
/// keeps the text, for pickling).
#[pyclass(frozen, from_py_object, module = "glider_toolkit._native")]
#[derive(Debug, Clone)]
pub(crate) struct ScheduleData {
    /// The name messages give it.
    source: String,
    /// The stages, validated without a capacity.
    schedule: Schedule,
}

#[pymethods]
impl ScheduleData {
    /// Parses and validates CSV text (any capacity); `source` names it in messages.
    #[new]
    fn new(text: &str, source: String) -> PyResult<Self> {
        let schedule = Schedule::from_csv_str(text, f64::INFINITY, &source).map_err(value)?;
        Ok(Self { source, schedule })
    }

    /// The stages as columns `t_start_s, fore_cmd_kg, aft_cmd_kg, max_rate_kg_per_s`
    /// (commands checked against `capacity` (kg), when given).
    #[pyo3(signature = (capacity=None))]
    fn rows(&self, py: Python<'_>, capacity: Option<f64>) -> PyResult<Py<PyAny>> {
        let s = self.at_capacity(capacity.unwrap_or(f64::INFINITY))?;
        Ok(to_py(py, &schedule_json(&s))?.unbind())
    }
}

impl ScheduleData {
    /// The schedule with its commands checked against the engine capacity (kg): the message
    /// names the line of the CSV, as the file reader's does.
    pub(crate) fn at_capacity(&self, capacity: f64) -> Done<Schedule> {
        Schedule::new(self.schedule.stages().to_vec(), capacity, &self.source).map_err(value)
    }

    /// The schedule as identification reads it: the stages, checked against the capacity there.
    pub(crate) fn as_input(&self) -> lsq_ident::Source {
        lsq_ident::Source::Stages { schedule: self.schedule.clone(), name: self.source.clone() }
    }
}

/// Parses and validates a vehicle's TOML text.
fn parse(text: &str, source: &str) -> Done<VehicleFile> {
    VehicleFile::from_toml_str(text, source).map_err(value)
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
pub(crate) fn schedule_from_path(path: &str) -> PyResult<(String, String)> {
    let (_, text) = read_file(path, |p| Schedule::from_csv_path(p, f64::INFINITY))?;
    Ok((text, path.to_string()))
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
