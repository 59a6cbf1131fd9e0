//! Where a flight log comes from, for the functions that take one: a CSV path (its columns
//! mapped as `--columns` maps them), float64 columns, or Slocum binary files (the log
//! `--dbd` makes), with the warnings the commands print on stderr for those files.
use crate::{Done, bad, open_file, value, within};
use glider_flight::{ColumnMap, FlightLog};
use pyo3::prelude::*;
use std::path::PathBuf;

/// The log's source settings, as the Python side passes them (a dict).
#[derive(Debug, Clone, FromPyObject)]
#[pyo3(from_item_all)]
pub(crate) struct LogSource {
    column_map: Option<String>,
    dbd: Option<Vec<String>>,
    cache_dir: Option<String>,
    lon: Option<f64>,
    lat: Option<f64>,
    pitch_scale: f64,
    pitch_offset: f64,
    engine: Option<String>,
    skip_bad_files: bool,
}

/// A log, its name in messages and reports, and the warnings of the files it was made from.
pub(crate) type Sourced = (FlightLog, String, Vec<String>);

impl LogSource {
    /// The log from exactly one of: the CSV at `path`, the `given` columns, the dbd files.
    pub(crate) fn log(&self, path: Option<&str>, given: Option<Done<FlightLog>>) -> Done<Sourced> {
        match (path, given, &self.dbd) {
            (Some(p), None, None) => {
                let map = match &self.column_map {
                    Some(text) => ColumnMap::parse(text).map_err(|e| within("columns", e))?,
                    None => ColumnMap::default(),
                };
                let (log, report) = open_file(p, |f| FlightLog::read_path(f, &map))?;
                // What the reader left out is said, as the command says it on stderr.
                let notes = report.notes().into_iter().map(|n| format!("{p}: {n}")).collect();
                Ok((log, p.to_string(), notes))
            }
            (None, Some(log), None) => {
                if self.column_map.is_some() {
                    return Err(bad("columns: maps the column names of a CSV path given as data".into()));
                }
                Ok((log?, "data".to_string(), Vec::new()))
            }
            (None, None, Some(_)) if self.column_map.is_some() => {
                Err(bad("columns: maps the column names of a CSV path given as data".into()))
            }
            (None, None, Some(files)) => self.dbd_log(files),
            _ => Err(bad("give the log as a path, as columns or as dbd files (one of them)".into())),
        }
    }

    /// The flight log of Slocum binary files, as `--dbd` makes it.
    fn dbd_log(&self, files: &[String]) -> Done<Sourced> {
        let (Some(lon), Some(lat)) = (self.lon, self.lat) else {
            return Err(bad("dbd needs lon and lat (the deployment's position, for Absolute Salinity)".into()));
        };
        let mut options = slocum_log::LogOptions::at(lon, lat);
        options.read.cache_dir = self.cache_dir.as_ref().map(PathBuf::from);
        options.read.skip_bad_files = self.skip_bad_files;
        options.pitch_scale = self.pitch_scale;
        options.pitch_offset = self.pitch_offset;
        options.engine = self.engine.clone();
        let paths: Vec<PathBuf> = files.iter().map(PathBuf::from).collect();
        let table = slocum_log::build_log(&paths, &options).map_err(|e| within("dbd flight log", e))?;
        let name = format!("the {} --dbd files", files.len());
        let (log, _) = FlightLog::read(table.to_csv().as_bytes(), &name, &ColumnMap::default()).map_err(value)?;
        let warnings = table.skipped_files.iter().map(|e| format!("left out {e}")).chain(table.warnings());
        Ok((log, name, warnings.collect()))
    }
}
