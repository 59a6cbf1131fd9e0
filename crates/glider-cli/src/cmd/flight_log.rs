//! `glider flight-log`: the steady-flight calibration log (the input of `flight-fit`) made
//! from a Slocum glider's binary files, with TEOS-10 in-situ density.
use crate::cmd::dbd::ReadArgs;
use crate::common::{Outputs, print_json, print_stdout};
use anyhow::{Context, Result};
use serde_json::json;
use slocum_log::{FlightLogTable, LogOptions};
use std::path::PathBuf;

/// Flags of `glider flight-log`.
#[derive(Debug, clap::Args)]
#[command(
    allow_negative_numbers = true,
    after_help = "Example (the comet deployment of Merckelbach et al. 2019):\n  glider flight-log tests/data/comet-2016-174/dbd/*.[de]bd --cache-dir tests/data/comet-2016-174/dbd/cache \\\n    --pitch-scale 0.86 --pitch-offset -0.004 --lon 15 --lat 54 --out comet.csv"
)]
pub struct Args {
    #[command(flatten)]
    pub log: LogArgs,
    /// Write the log (CSV) to this file (default: stdout).
    #[arg(long, value_name = "log.csv")]
    pub out: Option<PathBuf>,
    /// With --out: print a JSON summary instead of one line.
    #[arg(long)]
    pub json: bool,
}

/// How the log is made from the files (also for `flight-fit --dbd`).
#[derive(Debug, Clone, clap::Args)]
pub struct LogArgs {
    #[command(flatten)]
    pub read: ReadArgs,
    /// Pitch correction: pitch_rad = scale m_pitch + offset.
    #[arg(long, value_name = "K", default_value_t = 1.0)]
    pub pitch_scale: f64,
    /// Pitch correction offset (rad).
    #[arg(long, value_name = "RAD", default_value_t = 0.0, allow_negative_numbers = true)]
    pub pitch_offset: f64,
    /// Longitude of the deployment (deg E), for Absolute Salinity (Baltic formula inside the
    /// Baltic Sea, Reference Salinity elsewhere).
    #[arg(long, value_name = "DEG", allow_negative_numbers = true)]
    pub lon: f64,
    /// Latitude of the deployment (deg N).
    #[arg(long, value_name = "DEG", allow_negative_numbers = true)]
    pub lat: f64,
    /// Engine sensor (cc) for buoyancy_change_cc; default: m_ballast_pumped (shallow
    /// gliders) or m_de_oil_vol (deep gliders), whichever changes in the files.
    #[arg(long, value_name = "SENSOR")]
    pub engine: Option<String>,
}

impl LogArgs {
    /// The log's options.
    pub fn options(&self) -> LogOptions {
        LogOptions {
            read: self.read.options(),
            pitch_scale: self.pitch_scale,
            pitch_offset: self.pitch_offset,
            lon: self.lon,
            lat: self.lat,
            engine: self.engine.clone(),
        }
    }
}

/// Makes the log from the files; files left out (with --skip-bad-files) are reported on
/// stderr.
pub fn build_log(args: &LogArgs) -> Result<FlightLogTable> {
    let log = slocum_log::build_log_with_progress(&args.read.files, &args.options(), crate::common::reading_progress())
        .context("flight log")?;
    for e in &log.skipped_files {
        eprintln!("warning: left out: {e}");
    }
    for w in log.warnings() {
        eprintln!("warning: {w}");
    }
    Ok(log)
}

/// Runs the command.
pub fn run(a: Args) -> Result<()> {
    let mut outputs = Outputs::plan(&[("--out", a.out.as_ref())])?;
    let log = build_log(&a.log)?;
    let csv = log.to_csv();
    let Some(out) = &a.out else { return print_stdout(&csv) };
    outputs.put("--out", csv.into_bytes());
    outputs.commit()?;
    let n = log.time_s.len();
    let (start, end) = (log.time_s[0], log.time_s[n - 1]);
    if a.json {
        print_json(&json!({
            "out": out.display().to_string(),
            "rows": n,
            "start_s": start,
            "end_s": end,
            "engine": log.engine,
            "ctd_timestamp": log.ctd_timestamp,
            "dropped_no_timestamp": log.dropped_no_timestamp,
            "dropped_bad_time": log.dropped_bad_time,
            "files": log.files.len(),
            "skipped_files": log.skipped_files,
            "partial_files": log.partial_files,
        }))
    } else {
        print_stdout(&format!(
            "{}: {n} rows, {:.2} h from {start:.3} s, engine {}, {} CTD cycles without a timestamp left out, {} files\n",
            out.display(),
            (end - start) / 3600.0,
            log.engine,
            log.dropped_no_timestamp,
            log.files.len()
        ))
    }
}
