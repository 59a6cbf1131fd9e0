//! The steady-flight calibration log (the input of `glider flight-fit`) made from a Slocum
//! glider's binary files, by the recipe of Merckelbach et al. (2019) as their comet data set
//! was made:
//!
//! 1. all files read as one time-ordered data set ([`slocum_dbd::Mission`]);
//! 2. the CTD's samples: `sci_water_pressure` (bar), `sci_water_cond` (S/m) and
//!    `sci_water_temp` (degC) at the cycles of the CTD's own timestamp
//!    `sci_ctd41cp_timestamp`, whose value is the sample's time; the flight sensors `m_pitch`
//!    (rad) and the engine (`m_ballast_pumped` or `m_de_oil_vol`, cc) interpolated linearly
//!    in the science computer's time onto those cycles (the first or last value held beyond
//!    a sensor's time span, as numpy's `interp` does); rows whose timestamp is not > 0 left
//!    out;
//! 3. `pitch_rad = scale m_pitch + offset` (a tilt-sensor correction, identity by default);
//! 4. density by TEOS-10 ([`seawater::insitu_density_slocum`]) at the given position;
//! 5. when the files log the pitch battery's position `m_battpos` (inches, positive forward),
//!    it is interpolated onto the CTD cycles as the engine is, and written in metres
//!    (`battery_position_m = 0.0254 m_battpos`); files that do not log it give no such column.
use seawater::SeawaterError;
use slocum_dbd::{DbdError, Mission, Outside, ReadOptions, interpolate};
use std::fmt::Write;
use std::path::PathBuf;

/// The Sea-Bird CTD41CP's timestamp, the time of each row.
pub const CTD_TIME: &str = "sci_ctd41cp_timestamp";
/// The CTDs' timestamps, in the order they are tried: the Sea-Bird CTD41CP's, the RBR
/// legato's (both CTDs write `sci_water_pressure`, `sci_water_cond`, `sci_water_temp`).
pub const CTD_TIMES: [&str; 2] = [CTD_TIME, "sci_rbrctd_timestamp"];
/// CTD pressure (bar).
pub const PRESSURE: &str = "sci_water_pressure";
/// CTD conductivity (S/m).
pub const CONDUCTIVITY: &str = "sci_water_cond";
/// CTD temperature (degC).
pub const TEMPERATURE: &str = "sci_water_temp";
/// Measured pitch (rad).
pub const PITCH: &str = "m_pitch";
/// Engine sensors, in the order they are tried: the shallow glider's buoyancy pump, the deep
/// glider's oil volume (cc).
pub const ENGINES: [&str; 2] = ["m_ballast_pumped", "m_de_oil_vol"];
/// Position of the pitch battery (inches, positive forward), read when the files log it.
pub const BATTERY: &str = "m_battpos";
/// Metres per inch, converting [`BATTERY`] into `battery_position_m`.
pub const METRES_PER_INCH: f64 = 0.0254;

/// What can go wrong making the log.
#[derive(Debug, thiserror::Error)]
pub enum LogError {
    /// Reading the files.
    #[error(transparent)]
    Read(#[from] DbdError),
    /// No engine sensor has varying values.
    #[error(
        "neither m_ballast_pumped nor m_de_oil_vol changes in these files (found: {found}); name the engine sensor"
    )]
    NoEngine {
        /// What was found of each.
        found: String,
    },
    /// The CTD gave no sample with a timestamp > 0.
    #[error("no CTD sample with sci_ctd41cp_timestamp > 0 in these files")]
    NoSamples,
    /// No CTD sample has a flight-computer cycle near it.
    #[error(
        "none of the {samples} CTD samples has a flight-computer cycle within {MAX_FLIGHT_GAP_S} s: the science and \
         flight files given are of different segments (give each science file with its own flight file)"
    )]
    NoFlightCycles {
        /// The CTD samples with a timestamp.
        samples: usize,
    },
    /// A sample's density cannot be computed.
    #[error("CTD sample at {time_s} s (row {row}): {source}")]
    Density {
        /// The sample's time (s since 1970).
        time_s: f64,
        /// Row of the log, from 1.
        row: usize,
        /// Why.
        source: SeawaterError,
    },
    /// An option out of range.
    #[error("{name} = {} is outside {range}", ballast_actuator::show_number(*.value))]
    Option {
        /// The option.
        name: &'static str,
        /// Its value.
        value: f64,
        /// The valid range.
        range: &'static str,
    },
}

/// How the log is made.
#[derive(Debug, Clone, PartialEq)]
pub struct LogOptions {
    /// How the files are read (cache folder, initial cycle, bad files).
    pub read: ReadOptions,
    /// Pitch correction scale (1 by default; 0.86 for comet's tilt sensor).
    pub pitch_scale: f64,
    /// Pitch correction offset `[rad]` (0 by default; -0.004 for comet).
    pub pitch_offset: f64,
    /// Longitude of the deployment `[deg E]`, for Absolute Salinity.
    pub lon: f64,
    /// Latitude of the deployment `[deg N]`.
    pub lat: f64,
    /// Engine sensor; `None` chooses the first of [`ENGINES`] whose values change.
    pub engine: Option<String>,
}

impl LogOptions {
    /// Defaults at a position: no pitch correction, engine chosen automatically.
    pub fn at(lon: f64, lat: f64) -> Self {
        Self { read: ReadOptions::default(), pitch_scale: 1.0, pitch_offset: 0.0, lon, lat, engine: None }
    }
}

/// The log, one row per CTD sample.
#[derive(Debug, Clone, PartialEq)]
pub struct FlightLogTable {
    /// Sample time (the CTD's timestamp) `[s]` since 1970-01-01 UTC.
    pub time_s: Vec<f64>,
    /// Pressure (bar).
    pub pressure_bar: Vec<f64>,
    /// Corrected pitch (rad).
    pub pitch_rad: Vec<f64>,
    /// Engine displacement relative to neutral (cm^3).
    pub buoyancy_change_cc: Vec<f64>,
    /// In-situ density (kg/m^3).
    pub density_kg_m3: Vec<f64>,
    /// Position of the pitch battery (m, positive forward: `0.0254 m_battpos`); `None` when the
    /// files do not log [`BATTERY`] (no file writes it, or it has no value).
    pub battery_position_m: Option<Vec<f64>>,
    /// The engine sensor used.
    pub engine: String,
    /// The CTD timestamp the rows follow (one of [`CTD_TIMES`]).
    pub ctd_timestamp: String,
    /// CTD cycles left out because their timestamp was not > 0.
    pub dropped_no_timestamp: usize,
    /// CTD cycles left out because their timestamp is beyond [`MAX_TIME_S`] or not after the
    /// latest kept one (a clock stepped back: the overlap is removed, as the CSV reader does).
    pub dropped_bad_time: usize,
    /// CTD cycles left out because no flight-computer cycle is within [`MAX_FLIGHT_GAP_S`]:
    /// their pitch, pump and battery would be held across the gap.
    pub dropped_no_flight: usize,
    /// Files left out as unreadable (with `skip_bad_files`), with why.
    pub skipped_files: Vec<String>,
    /// Partial files read to their last whole data cycle (no end tag, or cut inside a cycle),
    /// then files left out for repeating a segment another file holds: one line each naming
    /// the file ([`slocum_dbd::Mission::warnings`]).
    pub partial_files: Vec<String>,
    /// The files read.
    pub files: Vec<PathBuf>,
}

impl FlightLogTable {
    /// The log as CSV with the columns `glider flight-fit` reads:
    /// `time_s,pressure_bar,pitch_rad,buoyancy_change_cc,density_kg_m3`, then
    /// `battery_position_m` when the log has it; each number the shortest decimal that reads
    /// back to the same double.
    pub fn to_csv(&self) -> String {
        let battery = self.battery_position_m.as_deref();
        let mut s = String::with_capacity(self.time_s.len() * if battery.is_some() { 120 } else { 96 });
        s.push_str("time_s,pressure_bar,pitch_rad,buoyancy_change_cc,density_kg_m3");
        s.push_str(if battery.is_some() { ",battery_position_m\n" } else { "\n" });
        for i in 0..self.time_s.len() {
            let _ = write!(
                s,
                "{:?},{:?},{:?},{:?},{:?}",
                self.time_s[i],
                self.pressure_bar[i],
                self.pitch_rad[i],
                self.buoyancy_change_cc[i],
                self.density_kg_m3[i]
            );
            let _ = match battery {
                Some(b) => writeln!(s, ",{:?}", b[i]),
                None => writeln!(s),
            };
        }
        s
    }
}

/// The flight computer's clock: its cycles say when the flight sensors were read.
pub const FLIGHT_CLOCK: &str = "m_present_time";
/// The farthest a CTD cycle may be from a flight cycle (s): the flight computer writes a cycle
/// every few seconds while it runs, so a longer gap is a file that is not there.
pub const MAX_FLIGHT_GAP_S: f64 = 60.0;

/// Whether a time of the increasing `times` is within `gap` of `t`.
fn near(times: &[f64], t: f64, gap: f64) -> bool {
    let k = times.partition_point(|&x| x < t);
    let after = times.get(k).is_some_and(|&x| x - t <= gap);
    let before = k > 0 && t - times[k - 1] <= gap;
    after || before
}

/// The largest CTD timestamp kept (s): 1e10 s is the year 2286 in Unix time (a corrupt
/// `1e308` would otherwise become the time of a row).
pub const MAX_TIME_S: f64 = 1e10;

impl FlightLogTable {
    /// Everything a user is told about how the rows differ from the files as given: the
    /// partial and repeated files ([`FlightLogTable::partial_files`]), then the CTD cycles
    /// left out for their timestamps.
    pub fn warnings(&self) -> Vec<String> {
        let mut out = self.partial_files.clone();
        if self.dropped_bad_time > 0 {
            out.push(format!(
                "{} CTD cycles left out: their {} is beyond 1e10 s or not after the latest kept one (a clock \
                 stepped back: the overlap is removed)",
                self.dropped_bad_time, self.ctd_timestamp
            ));
        }
        if self.dropped_no_flight > 0 {
            out.push(format!(
                "{} CTD cycles left out: no flight-computer cycle within {MAX_FLIGHT_GAP_S} s, so their pitch, pump \
                 and battery are unknown (a science file without its segment's flight file, or a flight file left out)",
                self.dropped_no_flight
            ));
        }
        out
    }
}

/// Makes the log from the glider's files (flight and science files together).
pub fn build_log(files: &[PathBuf], options: &LogOptions) -> Result<FlightLogTable, LogError> {
    build_log_with_progress(files, options, None)
}

/// [`build_log`], telling `progress` `(files read, files to read)` as the files are read.
pub fn build_log_with_progress(
    files: &[PathBuf],
    options: &LogOptions,
    progress: Option<slocum_dbd::Progress>,
) -> Result<FlightLogTable, LogError> {
    for (name, value, lo, hi, range) in [
        ("lon", options.lon, -360.0, 360.0, "-360..=360 deg"),
        ("lat", options.lat, -90.0, 90.0, "-90..=90 deg"),
        ("pitch-scale", options.pitch_scale, 0.1, 10.0, "0.1..=10"),
        ("pitch-offset", options.pitch_offset, -1.0, 1.0, "-1..=1 rad"),
    ] {
        if !(value >= lo && value <= hi) {
            return Err(LogError::Option { name, value, range });
        }
    }
    let mut m = Mission::open(files, options.read.clone())?;
    if let Some(p) = progress {
        m.set_progress(p);
    }
    // One pass over the files: the CTD timestamps logged, the CTD, the pitch, the engine
    // candidates and the battery (last, when logged) together.
    let clocks: Vec<&str> = CTD_TIMES.iter().copied().filter(|c| m.source(c).is_some()).collect();
    if clocks.is_empty() {
        return Err(LogError::Read(DbdError::UnknownSensor { name: CTD_TIMES.join(" or ") }));
    }
    let mut names = clocks.clone();
    names.extend([PRESSURE, CONDUCTIVITY, TEMPERATURE, PITCH]);
    match &options.engine {
        Some(e) => names.push(e.as_str()),
        None => names.extend(ENGINES.iter().filter(|e| m.source(e).is_some())),
    }
    let logs_battery = m.source(BATTERY).is_some();
    if logs_battery {
        names.push(BATTERY);
    }
    let has_flight_clock = m.source(FLIGHT_CLOCK).is_some();
    if has_flight_clock {
        names.push(FLIGHT_CLOCK);
    }
    let mut s = m.series(&names)?;
    let flight_cycles: Option<Vec<f64>> = if has_flight_clock { s.pop().map(|c| c.time) } else { None };
    // The first CTD whose timestamp holds a sample (dbdreader's rule, get_CTD_sync).
    let clock = (0..clocks.len()).find(|&k| s[k].value.iter().any(|&v| v > 0.0)).unwrap_or(0);
    let ctd_timestamp = clocks[clock].to_string();
    let mut s: Vec<slocum_dbd::Series> =
        s.drain(..).enumerate().filter(|(k, _)| *k >= clocks.len() || *k == clock).map(|(_, x)| x).collect();
    let battery = if logs_battery { s.pop().filter(|b| !b.value.is_empty()) } else { None };
    let engine = match &options.engine {
        Some(e) => e.clone(),
        None => choose_engine(&s[5..])?,
    };
    let k = 5 + s[5..].iter().position(|x| x.name == engine).expect("the engine was read");
    s.swap(5, k);
    let base = &s[0];
    let (mut keep, dropped_no_timestamp, dropped_bad_time) = usable_times(&base.value);
    // A CTD cycle far from every flight cycle would take the flight sensors held across the
    // gap (a science file with another segment's flight file, a flight file left out).
    let before = keep.len();
    if let Some(cycles) = &flight_cycles {
        keep.retain(|&i| near(cycles, base.time[i], MAX_FLIGHT_GAP_S));
    }
    let dropped_no_flight = before - keep.len();
    if keep.is_empty() && dropped_no_flight > 0 {
        return Err(LogError::NoFlightCycles { samples: dropped_no_flight });
    }
    if keep.is_empty() {
        return Err(LogError::NoSamples);
    }
    // Times of the kept CTD cycles on the science computer's clock.
    let at: Vec<f64> = keep.iter().map(|&i| base.time[i]).collect();
    let column = |k: usize| interpolate(&s[k].time, &s[k].value, &at, Outside::Hold);
    let (p, c, t, pitch, engine_cc) = (column(1), column(2), column(3), column(4), column(5));
    let battery_position_m = battery
        .map(|b| interpolate(&b.time, &b.value, &at, Outside::Hold).into_iter().map(|x| METRES_PER_INCH * x).collect());
    let mut density = Vec::with_capacity(at.len());
    for i in 0..at.len() {
        let rho = seawater::insitu_density_slocum(c[i], t[i], p[i], options.lon, options.lat)
            .map_err(|source| LogError::Density { time_s: base.value[keep[i]], row: i + 1, source })?;
        density.push(rho);
    }
    Ok(FlightLogTable {
        time_s: keep.iter().map(|&i| base.value[i]).collect(),
        pressure_bar: p,
        pitch_rad: pitch.iter().map(|&x| options.pitch_scale * x + options.pitch_offset).collect(),
        buoyancy_change_cc: engine_cc,
        density_kg_m3: density,
        battery_position_m,
        engine,
        ctd_timestamp,
        dropped_no_timestamp,
        dropped_bad_time,
        dropped_no_flight,
        skipped_files: m.skipped().iter().map(|e| e.to_string()).collect(),
        partial_files: m.warnings(),
        files: m.paths().map(|p| p.to_path_buf()).collect(),
    })
}

/// The CTD cycles whose timestamps make the rows: those > 0, at most [`MAX_TIME_S`] and after
/// the latest kept one; with the numbers left out without a timestamp and for a bad one.
fn usable_times(stamps: &[f64]) -> (Vec<usize>, usize, usize) {
    let mut latest = f64::NEG_INFINITY;
    let (mut none, mut bad) = (0, 0);
    let mut keep = Vec::with_capacity(stamps.len());
    for (i, &t) in stamps.iter().enumerate() {
        if !(t > 0.0) {
            none += 1;
        } else if t <= MAX_TIME_S && t > latest {
            latest = t;
            keep.push(i);
        } else {
            bad += 1;
        }
    }
    (keep, none, bad)
}

/// The first of the engine sensors read (in the order of [`ENGINES`]) whose values change.
fn choose_engine(read: &[slocum_dbd::Series]) -> Result<String, LogError> {
    let mut found = Vec::new();
    for name in ENGINES {
        let Some(s) = read.iter().find(|s| s.name == name) else {
            found.push(format!("{name} not logged"));
            continue;
        };
        let (lo, hi) = s.value.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
        if hi > lo {
            return Ok(name.to_string());
        }
        found.push(format!("{name} {} values, constant", s.value.len()));
    }
    Err(LogError::NoEngine { found: found.join(", ") })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Reliability round 2, item 4: a reversed or a 1e308 CTD timestamp gave decreasing or 1e308
    /// `time_s`; such cycles are left out and counted, as the CSV reader removes a clock step.
    #[test]
    fn bad_ctd_timestamps_are_left_out_and_counted() {
        assert_eq!(usable_times(&[1.0, 2.0, 1e308, 3.0, 0.0, 4.0]), (vec![0, 1, 3, 5], 1, 1));
        // A clock stepped back: the overlap until it passes the latest kept time is removed.
        assert_eq!(usable_times(&[10.0, 11.0, 12.0, 9.0, 10.5, 12.0, 13.0]), (vec![0, 1, 2, 6], 0, 3));
        // Reversed: only the first is after every earlier one.
        assert_eq!(usable_times(&[5.0, 4.0, 3.0]), (vec![0], 0, 2));
        assert_eq!(usable_times(&[f64::NAN, -1.0, 1e10, 1.0000000001e10]), (vec![2], 2, 1));
    }

    /// Reliability round 2, item 5: `--pitch-scale 1e308` printed 309 digits.
    #[test]
    fn options_out_of_range_print_short_numbers() {
        let e = LogError::Option { name: "pitch-scale", value: 1e308, range: "0.1..=10" };
        assert_eq!(e.to_string(), "pitch-scale = 1e308 is outside 0.1..=10");
        let e = LogError::Option { name: "lat", value: 95.5, range: "-90..=90 deg" };
        assert_eq!(e.to_string(), "lat = 95.5 is outside -90..=90 deg");
    }

    #[test]
    fn a_time_is_near_the_flight_cycles_within_the_gap() {
        let cycles = [100.0, 104.0, 200.0];
        assert!(near(&cycles, 102.0, 60.0) && near(&cycles, 150.0, 60.0) && near(&cycles, 260.0, 60.0));
        assert!(!near(&cycles, 30.0, 60.0) && !near(&cycles, 261.0, 60.0) && !near(&[], 1.0, 60.0));
    }
}
