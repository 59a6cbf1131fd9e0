//! A glider flight log (CSV): `time_s,pressure_bar,pitch_rad,buoyancy_change_cc,density_kg_m3`,
//! optional `u_adcp_m_s` (cells may be empty), extra columns allowed, any column order; and the
//! observed vertical speed from pressure by central differences.
use super::model::{FlightInput, G};
use std::path::Path;
use thiserror::Error;

/// The required columns, in the documented order.
pub const REQUIRED_COLUMNS: [&str; 5] = ["time_s", "pressure_bar", "pitch_rad", "buoyancy_change_cc", "density_kg_m3"];
/// The optional column of measured speed through water.
pub const ADCP_COLUMN: &str = "u_adcp_m_s";

/// Why a log cannot be read. Lines are 1-based and count the header.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum LogError {
    /// The file could not be read.
    #[error("{source_name}: cannot read: {message}")]
    Io {
        /// File name.
        source_name: String,
        /// The operating-system message.
        message: String,
    },
    /// A required column is absent from the header.
    #[error(
        "{source_name}: line 1: missing column `{column}` (need time_s, pressure_bar, pitch_rad, \
         buoyancy_change_cc, density_kg_m3; u_adcp_m_s optional)"
    )]
    MissingColumn {
        /// File name.
        source_name: String,
        /// The missing column.
        column: &'static str,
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
    /// Time decreases.
    #[error(
        "{source_name}: line {line}, column `time_s`: time {found} s is before the previous \
         sample's {previous} s (time must not decrease)"
    )]
    NonMonotonicTime {
        /// File name.
        source_name: String,
        /// 1-based line.
        line: usize,
        /// Previous time [s].
        previous: f64,
        /// This time [s].
        found: f64,
    },
    /// Fewer than three samples (central differences need three).
    #[error("{source_name}: {rows} data rows (need at least 3)")]
    TooShort {
        /// File name.
        source_name: String,
        /// Data rows read.
        rows: usize,
    },
}

/// A flight log in the units of the file.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FlightLog {
    /// Time [s], non-decreasing (a Slocum log repeats a stamp now and then at the surface).
    pub time_s: Vec<f64>,
    /// Pressure [bar] (10 dbar; in dbar it is the depth in m, as gliderflight takes it).
    pub pressure_bar: Vec<f64>,
    /// Pitch [rad], negative nose down.
    pub pitch_rad: Vec<f64>,
    /// Buoyancy change relative to neutral [cm^3].
    pub buoyancy_change_cc: Vec<f64>,
    /// In-situ density [kg/m^3].
    pub density_kg_m3: Vec<f64>,
    /// Measured speed through water [m/s] where available (`None` for an empty cell); `None`
    /// altogether when the column is absent.
    pub u_adcp_m_s: Option<Vec<Option<f64>>>,
}

impl FlightLog {
    /// Reads a log file.
    pub fn from_path(path: &Path) -> Result<Self, LogError> {
        let name = path.display().to_string();
        let text = std::fs::read_to_string(path)
            .map_err(|e| LogError::Io { source_name: name.clone(), message: e.to_string() })?;
        Self::from_csv_str(&text, &name)
    }

    /// Parses CSV text; `source_name` names it in errors.
    pub fn from_csv_str(text: &str, source_name: &str) -> Result<Self, LogError> {
        let mut lines = text.lines().enumerate().map(|(i, l)| (i + 1, l.trim_end_matches('\r')));
        let header: Vec<&str> = lines.next().map(|(_, l)| l.split(',').map(str::trim).collect()).unwrap_or_default();
        let find = |c: &str| header.iter().position(|h| *h == c);
        let mut idx = [0usize; 5];
        for (k, c) in REQUIRED_COLUMNS.iter().enumerate() {
            idx[k] = find(c).ok_or(LogError::MissingColumn { source_name: source_name.to_string(), column: c })?;
        }
        let adcp = find(ADCP_COLUMN);
        let mut log = FlightLog { u_adcp_m_s: adcp.map(|_| Vec::new()), ..Default::default() };
        for (line, l) in lines {
            if l.trim().is_empty() {
                continue;
            }
            let cells: Vec<&str> = l.split(',').map(str::trim).collect();
            let bad = |col: usize, text: &str, expected: &'static str| LogError::BadValue {
                source_name: source_name.to_string(),
                line,
                column: header[col].to_string(),
                text: text.to_string(),
                expected,
            };
            let mut v = [0.0; 5];
            for k in 0..5 {
                let text = cells.get(idx[k]).copied().unwrap_or("");
                let x: f64 = text.parse().map_err(|_| bad(idx[k], text, "is not a number"))?;
                if !x.is_finite() {
                    return Err(bad(idx[k], text, "is not finite"));
                }
                v[k] = x;
            }
            let [t, p, pitch, dv, rho] = v;
            if !(pitch.abs() < std::f64::consts::FRAC_PI_2) {
                return Err(bad(idx[2], cells[idx[2]], "must be in (-pi/2, pi/2) rad"));
            }
            if !(rho > 0.0) {
                return Err(bad(idx[4], cells[idx[4]], "must be > 0 kg/m^3"));
            }
            if let Some(&previous) = log.time_s.last()
                && !(t >= previous)
            {
                return Err(LogError::NonMonotonicTime {
                    source_name: source_name.to_string(),
                    line,
                    previous,
                    found: t,
                });
            }
            if let (Some(col), Some(u)) = (adcp, log.u_adcp_m_s.as_mut()) {
                let text = cells.get(col).copied().unwrap_or("");
                let x = if text.is_empty() || text.eq_ignore_ascii_case("nan") {
                    None
                } else {
                    let x: f64 = text.parse().map_err(|_| bad(col, text, "is not a number or empty"))?;
                    if !(x.is_finite() && x >= 0.0) {
                        return Err(bad(col, text, "must be a speed >= 0 m/s or empty"));
                    }
                    Some(x)
                };
                u.push(x);
            }
            log.time_s.push(t);
            log.pressure_bar.push(p);
            log.pitch_rad.push(pitch);
            log.buoyancy_change_cc.push(dv);
            log.density_kg_m3.push(rho);
        }
        if log.len() < 3 {
            return Err(LogError::TooShort { source_name: source_name.to_string(), rows: log.len() });
        }
        Ok(log)
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.time_s.len()
    }

    /// Whether the log has no samples.
    pub fn is_empty(&self) -> bool {
        self.time_s.is_empty()
    }

    /// Sample `i` in SI units (p [Pa] = 1e5 bar, dV [m^3] = 1e-6 cc).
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

    /// Observed vertical speed dh/dt = -(dp/dt) / (rho0 g) [m/s], positive up: central
    /// differences (p_{i+1} - p_{i-1}) / (t_{i+1} - t_{i-1}) on the real sample times, one-sided
    /// at the ends (numpy's `gradient(p) / gradient(t)`, as gliderflight computes it). NaN where
    /// the two neighbours share a time stamp; such samples are never fitted.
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
