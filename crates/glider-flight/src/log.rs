//! A glider flight log (CSV): `time_s,pressure_bar,pitch_rad,buoyancy_change_cc,density_kg_m3`,
//! optional `u_adcp_m_s` (cells may be empty) and `battery_position_m` (the pitch battery's
//! position, m, positive forward, as `glider flight-log` writes it from `m_battpos`), extra
//! columns allowed, any column order; and the observed vertical speed from pressure by central
//! differences.
//!
//! The reader is made for files as they come off real missions ([`FlightLog::read`]): headers
//! may be quoted and the file may start with a UTF-8 byte-order mark; a sample with an empty or
//! `NaN` cell in a required column, or in the battery column when there is one, is left out and
//! counted, not fatal; repeated time stamps and clock steps backwards are removed and reported
//! ([`super::clean`]); the columns may carry the glider's own sensor names through a
//! [`ColumnMap`]. Anything else that is not a finite number in range is an error naming the
//! file, the line and the column.
//! The checks of a row and the assembly of the log (`Assembler`) are shared with the reader
//! of columns of numbers (`columns.rs`).
use super::clean::{TimeEvent, monotonic_samples};
use super::model::{FlightInput, G};
use crate::bounded::{Bounded, MAX_LOG_BYTES};
use std::io::Read;
use std::path::Path;
use thiserror::Error;

/// The required columns, in the documented order.
pub const REQUIRED_COLUMNS: [&str; 5] = ["time_s", "pressure_bar", "pitch_rad", "buoyancy_change_cc", "density_kg_m3"];
/// The optional column of measured speed through water.
pub const ADCP_COLUMN: &str = "u_adcp_m_s";
/// The optional column of the pitch battery's position (m, positive forward).
pub const BATTERY_COLUMN: &str = "battery_position_m";
/// The battery positions accepted `[m]`: a Slocum's pitch battery travels a few centimetres
/// (comet: 1.6 to 36.7 mm forward), so a value beyond half a metre is a wrong unit (inches,
/// millimetres) or a wrong column.
pub const BATTERY_RANGE_M: std::ops::RangeInclusive<f64> = -0.5..=0.5;
/// The largest |time_s| (s): 1e10 s is the year 2286 in Unix time. A larger stamp is a wrong
/// unit or a corrupt cell (one `1e308` used to remove every later sample as a clock step).
pub const MAX_TIME_S: f64 = 1e10;
/// The pressures of a log (bar): a little below zero for a sensor's offset at the surface, up
/// to the deepest ocean.
pub const PRESSURE_RANGE_BAR: std::ops::RangeInclusive<f64> = -1.0..=1100.0;
/// The largest |buoyancy_change_cc| (cm^3): ten litres, beyond any glider's pump.
pub const MAX_BUOYANCY_CHANGE_CC: f64 = 1e4;
/// The densities of a log (kg/m^3): far around fresh and sea water, a wrong column outside.
pub const DENSITY_RANGE_KG_M3: std::ops::RangeInclusive<f64> = 500.0..=2000.0;

/// Why a log cannot be read. Lines are 1-based and count the header.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum LogError {
    /// The file could not be read.
    #[error("{source_name}: cannot read: {message}")]
    Io {
        /// File name.
        source_name: String,
        /// The operating-system or CSV-parser message.
        message: String,
    },
    /// A required column is absent from the header.
    #[error(
        "{source_name}: line 1: missing column `{column}` (need time_s, pressure_bar, pitch_rad, \
         buoyancy_change_cc, density_kg_m3; u_adcp_m_s, battery_position_m optional; --columns maps \
         other names)"
    )]
    MissingColumn {
        /// File name.
        source_name: String,
        /// The missing column (as the file should name it: mapped through the [`ColumnMap`]).
        column: String,
    },
    /// A column mapping that names no column of the log, or names one twice.
    #[error("column mapping `{item}`: {reason}")]
    BadMapping {
        /// The `name=column` item.
        item: String,
        /// What is wrong with it.
        reason: String,
    },
    /// A cell is not a finite number, is out of range, or is missing.
    #[error("{source_name}: line {line}, column `{column}`: `{text}` {expected}")]
    BadValue {
        /// File name.
        source_name: String,
        /// 1-based line.
        line: usize,
        /// Column name.
        column: String,
        /// The offending text.
        text: String,
        /// What was expected.
        expected: &'static str,
    },
    /// Fewer than three usable samples (central differences need three).
    #[error(
        "{source_name}: {rows} usable samples (need at least 3; {excluded} left out for empty or NaN cells, \
         {repeated} for repeating a time stamp, {stepped} after the clock stepped back)"
    )]
    TooShort {
        /// File name.
        source_name: String,
        /// Usable samples.
        rows: usize,
        /// Samples left out for missing values.
        excluded: usize,
        /// Samples left out for repeating the latest time stamp.
        repeated: usize,
        /// Samples removed after clock steps backwards (time going backwards).
        stepped: usize,
    },
    /// A required column is absent from the columns given as numbers ([`FlightLog::from_columns`]).
    #[error(
        "{source_name}: missing column `{column}` (need time_s, pressure_bar, pitch_rad, \
         buoyancy_change_cc, density_kg_m3; u_adcp_m_s, battery_position_m optional)"
    )]
    MissingArray {
        /// What the columns are called in messages.
        source_name: String,
        /// The missing column.
        column: String,
    },
    /// Columns given as numbers that differ in length.
    #[error("{source_name}: column `{column}` has {len} values, `{first}` has {first_len}")]
    Ragged {
        /// What the columns are called in messages.
        source_name: String,
        /// The column whose length differs from the first one's.
        column: String,
        /// Its length.
        len: usize,
        /// The first column.
        first: String,
        /// The first column's length.
        first_len: usize,
    },
    /// A number out of range in the columns given as numbers; rows count from 0 (numpy's and
    /// pandas' `iloc` index).
    #[error("{source_name}: row {row}, column `{column}`: `{value:?}` {expected}")]
    BadNumber {
        /// What the columns are called in messages.
        source_name: String,
        /// 0-based row.
        row: usize,
        /// Column name.
        column: String,
        /// The offending value.
        value: f64,
        /// What was expected.
        expected: &'static str,
    },
}

/// Names of the log's columns in the file: the canonical name unless mapped, e.g. the Slocum
/// sensors `time_s=sci_m_present_time,pressure_bar=sci_water_pressure,pitch_rad=m_pitch`.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct ColumnMap {
    /// (canonical name, column in the file).
    pairs: Vec<(&'static str, String)>,
}

impl ColumnMap {
    /// Parses `name=column,...`; `name` is one of [`REQUIRED_COLUMNS`], [`ADCP_COLUMN`] or
    /// [`BATTERY_COLUMN`].
    pub fn parse(text: &str) -> Result<Self, LogError> {
        let mut pairs: Vec<(&'static str, String)> = Vec::new();
        for item in text.split(',').map(str::trim).filter(|s| !s.is_empty()) {
            let bad = |reason: String| LogError::BadMapping { item: item.to_string(), reason };
            let (name, column) = item.split_once('=').ok_or_else(|| bad("not name=column".into()))?;
            let (name, column) = (name.trim(), column.trim());
            let canonical =
                REQUIRED_COLUMNS.iter().chain([&ADCP_COLUMN, &BATTERY_COLUMN]).find(|c| **c == name).ok_or_else(
                    || {
                        bad(format!(
                            "`{name}` is not a log column (one of time_s, pressure_bar, pitch_rad, \
                             buoyancy_change_cc, density_kg_m3, u_adcp_m_s, battery_position_m)"
                        ))
                    },
                )?;
            if column.is_empty() {
                return Err(bad("the column name is empty".into()));
            }
            if pairs.iter().any(|(c, _)| c == canonical) {
                return Err(bad(format!("`{name}` is mapped twice")));
            }
            if pairs.iter().any(|(_, col)| col == column) {
                return Err(bad(format!("column `{column}` is mapped twice")));
            }
            pairs.push((canonical, column.to_string()));
        }
        Ok(Self { pairs })
    }

    /// The file's name for the canonical column `name`.
    pub fn file_name<'a>(&'a self, name: &'a str) -> &'a str {
        self.pairs.iter().find(|(c, _)| *c == name).map_or(name, |(_, col)| col.as_str())
    }
}

/// What the reader left out or repaired, for the user to see (`glider flight-fit --json`:
/// `log`).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LogReport {
    /// Data rows in the file (blank lines not counted).
    pub rows: usize,
    /// Samples kept.
    pub samples: usize,
    /// Samples left out because a required cell was empty or NaN, per column (file names),
    /// in the order of [`REQUIRED_COLUMNS`], then [`BATTERY_COLUMN`] when the log has it (an
    /// empty or NaN battery cell leaves its sample out too); a sample is counted once, under its
    /// first such column.
    pub missing: Vec<(String, usize)>,
    /// Samples left out because their time stamp repeats the previous sample's.
    pub duplicate_times: usize,
    /// Clock steps backwards, each with the samples removed after it.
    pub clock_steps: Vec<ClockStep>,
}

impl LogReport {
    /// Samples left out for missing values (all columns).
    pub fn missing_total(&self) -> usize {
        self.missing.iter().map(|(_, n)| n).sum()
    }

    /// One line per repair (empty cells, repeated stamps, clock steps), as the commands print
    /// them.
    pub fn notes(&self) -> Vec<String> {
        let mut out = Vec::new();
        if self.missing_total() > 0 {
            let cols: Vec<String> =
                self.missing.iter().filter(|(_, n)| *n > 0).map(|(c, n)| format!("{c} {n}")).collect();
            out.push(format!("{} samples left out for empty or NaN cells ({})", self.missing_total(), cols.join(", ")));
        }
        if self.duplicate_times > 0 {
            out.push(format!("{} samples left out for repeating the previous time stamp", self.duplicate_times));
        }
        for s in &self.clock_steps {
            out.push(format!(
                "clock stepped back at line {} from {} s to {} s: {} samples removed",
                s.line, s.before_s, s.after_s, s.removed
            ));
        }
        out
    }
}

/// A clock step backwards and what was removed for it.
#[derive(Debug, Clone, PartialEq)]
pub struct ClockStep {
    /// 1-based line of the first sample whose time is before its predecessor's.
    pub line: usize,
    /// The latest time before the step (s).
    pub before_s: f64,
    /// The time after the step (s).
    pub after_s: f64,
    /// Samples removed: those whose time is not after `before_s`.
    pub removed: usize,
}

/// A flight log in the units of the file.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FlightLog {
    /// Time (s), strictly increasing.
    pub time_s: Vec<f64>,
    /// Pressure (bar) (10 dbar; in dbar it is the depth in m, as gliderflight takes it).
    pub pressure_bar: Vec<f64>,
    /// Pitch (rad), negative nose down.
    pub pitch_rad: Vec<f64>,
    /// Buoyancy change relative to neutral (cm^3).
    pub buoyancy_change_cc: Vec<f64>,
    /// In-situ density (kg/m^3).
    pub density_kg_m3: Vec<f64>,
    /// Measured speed through water (m/s) where available (`None` for an empty cell); `None`
    /// altogether when the column is absent.
    pub u_adcp_m_s: Option<Vec<Option<f64>>>,
    /// Position of the pitch battery (m, positive forward; in [`BATTERY_RANGE_M`]) at every
    /// sample (a sample without one is left out); `None` when the column is absent.
    pub battery_position_m: Option<Vec<f64>>,
}

/// Whether a cell holds no value (empty or NaN in any case).
fn is_missing(text: &str) -> bool {
    text.is_empty() || text.eq_ignore_ascii_case("nan")
}

/// Column `k`'s name as the reader matches it: without surrounding white space, and the first
/// one without a UTF-8 byte-order mark.
pub(crate) fn header_name(k: usize, name: &str) -> &str {
    if k == 0 { name.trim().trim_start_matches('\u{feff}').trim() } else { name.trim() }
}

/// Where the log's columns are among the header's names.
pub(crate) struct Layout {
    /// The required columns, in the order of [`REQUIRED_COLUMNS`].
    required: [usize; 5],
    /// The ADCP column, if there is one.
    adcp: Option<usize>,
    /// The battery column, if there is one.
    battery: Option<usize>,
}

impl Layout {
    /// The log's columns in `header` (names as [`header_name`] gives them), through `columns`;
    /// the first duplicate name wins. The error is the first required column missing, as the
    /// header should name it.
    pub(crate) fn find<S: AsRef<str>>(header: &[S], columns: &ColumnMap) -> Result<Self, String> {
        let find = |c: &str| header.iter().position(|h| h.as_ref() == c);
        let mut required = [0usize; 5];
        for (k, c) in REQUIRED_COLUMNS.iter().enumerate() {
            let name = columns.file_name(c);
            required[k] = find(name).ok_or_else(|| name.to_string())?;
        }
        Ok(Self {
            required,
            adcp: find(columns.file_name(ADCP_COLUMN)),
            battery: find(columns.file_name(BATTERY_COLUMN)),
        })
    }
}

/// One cell as a reader has it.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Cell {
    /// No value: an empty cell or NaN.
    Missing,
    /// A number.
    Number(f64),
    /// Text that is not a number.
    NotANumber,
}

/// Why a row cannot be taken: its header column and what was expected there.
pub(crate) struct Rejected {
    /// The header column.
    pub(crate) col: usize,
    /// What was expected.
    pub(crate) expected: &'static str,
}

/// The log as the rows come in, whatever they are read from: the checks of a sample, the
/// count of samples left out for missing values, and the time stamps made increasing at the
/// end. Both readers (CSV text, columns of numbers) build the log through it.
pub(crate) struct Assembler {
    layout: Layout,
    log: FlightLog,
    report: LogReport,
    /// Each sample's position in its source (the CSV line, the row of the columns).
    positions: Vec<usize>,
}

impl Assembler {
    /// An empty log for the columns of `layout` in `header`.
    pub(crate) fn new<S: AsRef<str>>(layout: Layout, header: &[S]) -> Self {
        let missing =
            layout.required.iter().chain(&layout.battery).map(|&k| (header[k].as_ref().to_string(), 0)).collect();
        let log = FlightLog {
            u_adcp_m_s: layout.adcp.map(|_| Vec::new()),
            battery_position_m: layout.battery.map(|_| Vec::new()),
            ..Default::default()
        };
        Self { layout, log, report: LogReport { missing, ..LogReport::default() }, positions: Vec::new() }
    }

    /// Adds the row at `position` whose header column `col` holds `cell(col)`: left out and
    /// counted when a required or battery cell has no value, an error when a value is not a
    /// number, not finite or out of range (an ADCP cell may have no value).
    pub(crate) fn push(&mut self, position: usize, cell: impl Fn(usize) -> Cell) -> Result<(), Rejected> {
        let idx = self.layout.required;
        self.report.rows += 1;
        let cells = idx.map(&cell);
        let battery = self.layout.battery.map(|col| (col, cell(col)));
        if let Some(k) = cells.iter().position(|c| matches!(c, Cell::Missing)) {
            self.report.missing[k].1 += 1;
            return Ok(());
        }
        if let Some((_, Cell::Missing)) = battery {
            self.report.missing[idx.len()].1 += 1;
            return Ok(());
        }
        let mut v = [0.0; 5];
        for k in 0..5 {
            let bad = |expected| Rejected { col: idx[k], expected };
            v[k] = match cells[k] {
                Cell::Number(x) if x.is_finite() => x,
                Cell::Number(_) => return Err(bad("is not finite")),
                Cell::Missing | Cell::NotANumber => return Err(bad("is not a number")),
            };
        }
        let [t, p, pitch, dv, rho] = v;
        if t.abs() > MAX_TIME_S {
            return Err(Rejected {
                col: idx[0],
                expected: "is not a time in s (|t| must be at most 1e10 s, the year 2286 in Unix time)",
            });
        }
        if !PRESSURE_RANGE_BAR.contains(&p) {
            return Err(Rejected {
                col: idx[1],
                expected: "is not a pressure in bar (must be in -1..=1100 bar; the deepest ocean is 1100 bar)",
            });
        }
        if dv.abs() > MAX_BUOYANCY_CHANGE_CC {
            return Err(Rejected {
                col: idx[3],
                expected: "is not a buoyancy change in cm^3 (must be in -10000..=10000 cc; pumps move a few hundred)",
            });
        }
        if !(pitch.abs() < std::f64::consts::FRAC_PI_2) {
            return Err(Rejected { col: idx[2], expected: "must be in (-pi/2, pi/2) rad" });
        }
        if !DENSITY_RANGE_KG_M3.contains(&rho) {
            return Err(Rejected { col: idx[4], expected: "is not a water density (must be in 500..=2000 kg/m^3)" });
        }
        let battery = match battery {
            None => None,
            Some((col, c)) => Some(match c {
                Cell::Number(x) if !x.is_finite() => return Err(Rejected { col, expected: "is not finite" }),
                Cell::Number(x) if BATTERY_RANGE_M.contains(&x) => x,
                Cell::Number(_) => {
                    return Err(Rejected { col, expected: "is a battery position outside -0.5..=0.5 m" });
                }
                Cell::Missing | Cell::NotANumber => return Err(Rejected { col, expected: "is not a number" }),
            }),
        };
        if let (Some(col), Some(u)) = (self.layout.adcp, self.log.u_adcp_m_s.as_mut()) {
            let bad = |expected| Rejected { col, expected };
            u.push(match cell(col) {
                Cell::Missing => None,
                Cell::Number(x) if x.is_finite() && x >= 0.0 => Some(x),
                Cell::Number(_) => return Err(bad("must be a speed >= 0 m/s or empty")),
                Cell::NotANumber => return Err(bad("is not a number or empty")),
            });
        }
        self.positions.push(position);
        let log = &mut self.log;
        log.time_s.push(t);
        log.pressure_bar.push(p);
        log.pitch_rad.push(pitch);
        log.buoyancy_change_cc.push(dv);
        log.density_kg_m3.push(rho);
        if let (Some(b), Some(x)) = (log.battery_position_m.as_mut(), battery) {
            b.push(x);
        }
        Ok(())
    }

    /// The log with strictly increasing times ([`monotonic_samples`]) and the report (clock
    /// steps at their samples' positions); too short a log is an error naming `source_name`.
    pub(crate) fn finish(self, source_name: &str) -> Result<(FlightLog, LogReport), LogError> {
        let Self { mut log, mut report, positions, .. } = self;
        let (keep, events) = monotonic_samples(&log.time_s);
        for e in events {
            match e {
                TimeEvent::Duplicate { .. } => report.duplicate_times += 1,
                TimeEvent::Backwards { index, before_s, after_s, removed } => {
                    report.clock_steps.push(ClockStep { line: positions[index], before_s, after_s, removed })
                }
            }
        }
        log.retain(&keep);
        report.samples = log.len();
        if log.len() < 3 {
            return Err(LogError::TooShort {
                source_name: source_name.to_string(),
                rows: log.len(),
                excluded: report.missing_total(),
                repeated: report.duplicate_times,
                stepped: report.clock_steps.iter().map(|c| c.removed).sum(),
            });
        }
        Ok((log, report))
    }
}

impl FlightLog {
    /// Reads a log file with the canonical column names.
    pub fn from_path(path: &Path) -> Result<Self, LogError> {
        Self::read_path(path, &ColumnMap::default()).map(|(log, _)| log)
    }

    /// Parses CSV text with the canonical column names; `source_name` names it in errors.
    pub fn from_csv_str(text: &str, source_name: &str) -> Result<Self, LogError> {
        Self::read(text.as_bytes(), source_name, &ColumnMap::default()).map(|(log, _)| log)
    }

    /// Reads a log file through a column map, with the report of what was left out.
    pub fn read_path(path: &Path, columns: &ColumnMap) -> Result<(Self, LogReport), LogError> {
        let name = path.display().to_string();
        let io = |message: String| LogError::Io { source_name: name.clone(), message };
        let file = std::fs::File::open(path).map_err(|e| io(e.to_string()))?;
        // A regular file is measured first; anything else (a pipe, /dev/zero) while it streams.
        if let Ok(meta) = file.metadata()
            && meta.is_file()
            && meta.len() > MAX_LOG_BYTES
        {
            return Err(io(format!("larger than {MAX_LOG_BYTES} bytes (1 GiB), the limit of a text input")));
        }
        Self::read(std::io::BufReader::new(file), &name, columns)
    }

    /// Reads CSV from `input` through a column map; `source_name` names it in errors.
    pub fn read<R: Read>(input: R, source_name: &str, columns: &ColumnMap) -> Result<(Self, LogReport), LogError> {
        let io = |message: String| LogError::Io { source_name: source_name.to_string(), message };
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(true)
            .flexible(true)
            .trim(csv::Trim::All)
            .from_reader(Bounded::new(input));
        let header: Vec<String> = reader
            .headers()
            .map_err(|e| io(e.to_string()))?
            .iter()
            .enumerate()
            .map(|(k, h)| header_name(k, h).to_string())
            .collect();
        let layout = Layout::find(&header, columns)
            .map_err(|column| LogError::MissingColumn { source_name: source_name.into(), column })?;
        let mut rows = Assembler::new(layout, &header);
        let mut record = csv::StringRecord::new();
        loop {
            match reader.read_record(&mut record) {
                Ok(false) => break,
                Ok(true) => {}
                Err(e) => return Err(io(e.to_string())),
            }
            let line = record.position().map_or(0, |p| p.line() as usize);
            if record.iter().all(str::is_empty) {
                continue;
            }
            let text = |col: usize| record.get(col).unwrap_or("");
            let cell = |col: usize| match text(col) {
                t if is_missing(t) => Cell::Missing,
                t => t.parse().map_or(Cell::NotANumber, Cell::Number),
            };
            rows.push(line, cell).map_err(|Rejected { col, expected }| LogError::BadValue {
                source_name: source_name.to_string(),
                line,
                column: header[col].clone(),
                text: text(col).to_string(),
                expected,
            })?;
        }
        rows.finish(source_name)
    }

    /// Keeps the samples whose `keep` entry is true.
    pub fn retain(&mut self, keep: &[bool]) {
        fn filter<T: Copy>(v: &mut Vec<T>, keep: &[bool]) {
            let mut k = keep.iter();
            v.retain(|_| *k.next().unwrap_or(&true));
        }
        filter(&mut self.time_s, keep);
        filter(&mut self.pressure_bar, keep);
        filter(&mut self.pitch_rad, keep);
        filter(&mut self.buoyancy_change_cc, keep);
        filter(&mut self.density_kg_m3, keep);
        if let Some(u) = self.u_adcp_m_s.as_mut() {
            filter(u, keep);
        }
        if let Some(b) = self.battery_position_m.as_mut() {
            filter(b, keep);
        }
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.time_s.len()
    }

    /// Whether the log has no samples.
    pub fn is_empty(&self) -> bool {
        self.time_s.is_empty()
    }

    /// Sample `i` in SI units (p (Pa) = 1e5 bar, dV (m^3) = 1e-6 cc).
    pub fn input(&self, i: usize) -> FlightInput {
        FlightInput {
            pitch: self.pitch_rad[i],
            rho: self.density_kg_m3[i],
            pressure_pa: self.pressure_bar[i] * 1e5,
            dv_m3: self.buoyancy_change_cc[i] * 1e-6,
        }
    }

    /// Pressure in dbar, taken as the depth in m for the depth window (as gliderflight does).
    pub fn depth_m(&self, i: usize) -> f64 {
        10.0 * self.pressure_bar[i]
    }

    /// The samples `r` of the log (every column, in order).
    pub fn slice(&self, r: std::ops::Range<usize>) -> FlightLog {
        FlightLog {
            time_s: self.time_s[r.clone()].to_vec(),
            pressure_bar: self.pressure_bar[r.clone()].to_vec(),
            pitch_rad: self.pitch_rad[r.clone()].to_vec(),
            buoyancy_change_cc: self.buoyancy_change_cc[r.clone()].to_vec(),
            density_kg_m3: self.density_kg_m3[r.clone()].to_vec(),
            u_adcp_m_s: self.u_adcp_m_s.as_ref().map(|u| u[r.clone()].to_vec()),
            battery_position_m: self.battery_position_m.as_ref().map(|b| b[r].to_vec()),
        }
    }

    /// The hydrostatic depth p / (rho0 g) of every sample (m): the depth whose rate of change
    /// is [`FlightLog::observed_vertical_speed`] (with rho0 = 1004 kg/m^3 1.5 % deeper than
    /// the pressure in dbar).
    pub fn hydrostatic_depth_m(&self, rho0: f64) -> Vec<f64> {
        self.pressure_bar.iter().map(|p| p * 1e5 / (rho0 * G)).collect()
    }

    /// Observed vertical speed dh/dt = -(dp/dt) / (rho0 g) (m/s), positive up: central
    /// differences (p_{i+1} - p_{i-1}) / (t_{i+1} - t_{i-1}) on the real sample times, one-sided
    /// at the ends (numpy's `gradient(p) / gradient(t)`, as gliderflight computes it). NaN where
    /// the two neighbours share a time stamp (a log built by hand may have them; the reader
    /// removes them); such samples are never fitted.
    pub fn observed_vertical_speed(&self, rho0: f64) -> Vec<f64> {
        let (t, p, n) = (&self.time_s, &self.pressure_bar, self.len());
        (0..n)
            .map(|i| {
                let (a, b) = (i.saturating_sub(1), (i + 1).min(n - 1));
                let dt = t[b] - t[a];
                if dt > 0.0 { -(p[b] - p[a]) * 1e5 / dt / (rho0 * G) } else { f64::NAN }
            })
            .collect()
    }
}
