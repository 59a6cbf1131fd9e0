//! A speed-through-water series from its own file (an ADCP processed apart from the flight
//! files), joined to a log by time stamp.
use crate::bounded::Bounded;
use crate::log::{FlightLog, LogError, header_name};
use std::path::Path;

/// The time stamps of a series and of a log match within this (s).
pub const MATCH_S: f64 = 1e-3;

/// Reads `time_s,u_adcp_m_s` (any column order, other columns allowed, empty or NaN speeds
/// left out) from `path`.
pub fn read_adcp(path: &Path) -> Result<Vec<(f64, f64)>, LogError> {
    let name = path.display().to_string();
    let io = |e: csv::Error| LogError::Io { source_name: name.clone(), message: e.to_string() };
    let file = std::fs::File::open(path).map_err(|e| io(e.into()))?;
    let mut reader =
        csv::ReaderBuilder::new().trim(csv::Trim::All).from_reader(Bounded::new(std::io::BufReader::new(file)));
    let header = reader.headers().map_err(io)?.clone();
    let column = |c: &str| {
        header.iter().enumerate().position(|(k, h)| header_name(k, h) == c).ok_or_else(|| LogError::MissingColumn {
            source_name: name.clone(),
            column: format!("{c} (an ADCP file needs time_s and u_adcp_m_s)"),
        })
    };
    let (t, u) = (column("time_s")?, column("u_adcp_m_s")?);
    let mut out = Vec::new();
    for (k, row) in reader.records().enumerate() {
        let row = row.map_err(io)?;
        let line = k + 2;
        let bad = |column: &str, text: &str, expected: &'static str| LogError::BadValue {
            source_name: name.clone(),
            line,
            column: column.into(),
            text: text.into(),
            expected,
        };
        let (tt, ut) = (row.get(t).unwrap_or(""), row.get(u).unwrap_or(""));
        if ut.is_empty() || ut.eq_ignore_ascii_case("nan") {
            continue;
        }
        let time: f64 = tt
            .parse()
            .ok()
            .filter(|v: &f64| v.is_finite())
            .ok_or_else(|| bad("time_s", tt, "is not a finite time (s)"))?;
        let speed: f64 = ut
            .parse()
            .ok()
            .filter(|v: &f64| v.is_finite() && (0.0..=5.0).contains(v))
            .ok_or_else(|| bad("u_adcp_m_s", ut, "is not a speed in 0..5 m/s"))?;
        out.push((time, speed));
    }
    Ok(out)
}

impl FlightLog {
    /// Replaces the log's ADCP column by the speeds of `series` at the samples whose times match
    /// within [`MATCH_S`]; returns how many matched.
    pub fn join_adcp(&mut self, series: &[(f64, f64)]) -> usize {
        let mut speed = vec![None; self.len()];
        let mut matched = 0;
        for &(time, value) in series {
            let k = self.time_s.partition_point(|&x| x < time - MATCH_S);
            if k < self.len() && (self.time_s[k] - time).abs() <= MATCH_S {
                speed[k] = Some(value);
                matched += 1;
            }
        }
        self.u_adcp_m_s = Some(speed);
        matched
    }
}
