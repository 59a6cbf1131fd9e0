//! `glider dbd`: what Slocum binary files hold (`info`) and their sensors as CSV (`export`).
use crate::common::{Outputs, print_json, print_stdout};
use anyhow::{Context, Result, bail};
use slocum_dbd::decode::Ending;
use slocum_dbd::info::computer_name;
use slocum_dbd::{Mission, ReadOptions};
use std::fmt::Write;
use std::path::PathBuf;

/// Flags of `glider dbd`.
#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(subcommand)]
    command: Sub,
}

#[derive(Debug, clap::Subcommand)]
enum Sub {
    /// Files, their segments, time spans and the sensors they write (units, bytes per value).
    Info(InfoArgs),
    /// Sensors as CSV: one row per data cycle that updated a listed sensor, or with --sync
    /// the other sensors interpolated onto the updates of one.
    Export(ExportArgs),
}

/// How the files are read (shared by the `dbd` subcommands and `flight-log`).
#[derive(Debug, Clone, clap::Args)]
pub struct ReadArgs {
    /// Slocum binary files: .dbd/.ebd/.sbd/.tbd/.mbd/.nbd or the compressed
    /// .dcd/.ecd/.scd/.tcd/.mcd/.ncd; flight and science files may be mixed.
    #[arg(value_name = "FILE", required = true)]
    pub files: Vec<PathBuf>,
    /// Folder of the sensor-list cache files (`<crc>.cac`); lists carried by files are written
    /// there.
    #[arg(long, value_name = "DIR")]
    pub cache_dir: Option<PathBuf>,
    /// Keep the first data cycle of each file (every sensor's initial value; skipped by
    /// default, as dbdreader does).
    #[arg(long)]
    pub keep_initial_line: bool,
    /// Leave out files that cannot be read (reported) instead of stopping.
    #[arg(long)]
    pub skip_bad_files: bool,
    /// Keep latitudes and longitudes in the glider's NMEA ddmm.mmmm form (default: decimal
    /// degrees, placeholders such as 69696969 dropped).
    #[arg(long)]
    pub nmea: bool,
}

impl ReadArgs {
    /// The reader's options.
    pub fn options(&self) -> ReadOptions {
        ReadOptions {
            cache_dir: self.cache_dir.clone(),
            keep_initial_cycle: self.keep_initial_line,
            nmea_to_decimal: !self.nmea,
            skip_bad_files: self.skip_bad_files,
        }
    }
}

/// Flags of `glider dbd info`.
#[derive(Debug, clap::Args)]
pub struct InfoArgs {
    #[command(flatten)]
    read: ReadArgs,
    /// Print one JSON object instead of tables.
    #[arg(long)]
    json: bool,
}

/// Flags of `glider dbd export`.
#[derive(Debug, clap::Args)]
pub struct ExportArgs {
    #[command(flatten)]
    read: ReadArgs,
    /// Sensors to export (comma separated), e.g. m_pitch,sci_water_pressure.
    #[arg(long, value_name = "A,B", required = true)]
    sensors: String,
    /// One row per update of this sensor, the others interpolated linearly in time onto those
    /// rows (empty outside their time span), as dbdreader's get_sync.
    #[arg(long, value_name = "S")]
    sync: Option<String>,
    /// Write the CSV to this file (default: stdout).
    #[arg(long, value_name = "F.csv")]
    out: Option<PathBuf>,
}

/// Runs the command.
pub fn run(a: Args) -> Result<()> {
    match a.command {
        Sub::Info(a) => info(a),
        Sub::Export(a) => export(a),
    }
}

/// Warnings for files left out and for partial files read to their last whole cycle, one line
/// each, on stderr (the data stays on stdout).
pub fn report_skipped(m: &Mission) {
    for e in m.skipped() {
        eprintln!("warning: left out: {e}");
    }
    for w in m.warnings() {
        eprintln!("warning: {w}");
    }
}

fn info(a: InfoArgs) -> Result<()> {
    let r = slocum_dbd::info(&a.read.files, &a.read.options())?;
    if a.json {
        return print_json(&r.to_json());
    }
    for e in &r.skipped {
        eprintln!("warning: left out: {e}");
    }
    for w in &r.warnings {
        eprintln!("warning: {w}");
    }
    let mut t = String::new();
    writeln!(
        t,
        "{:<40} {:<8} {:<24} {:>8} {:>18} {:>18}  end",
        "file", "computer", "segment", "cycles", "start_s", "end_s"
    )?;
    for f in &r.files {
        let (s, e) =
            f.span.map_or((String::from("-"), String::from("-")), |(s, e)| (format!("{s:.3}"), format!("{e:.3}")));
        let end = match f.ending {
            Ending::EndTag { .. } => "tag",
            Ending::NoEndTag { .. } => "no tag (partial)",
            Ending::Cut { .. } => "cut (partial)",
        };
        writeln!(
            t,
            "{:<40} {:<8} {:<24} {:>8} {:>18} {:>18}  {end}",
            f.path.display(),
            computer_name(f.computer),
            f.segment,
            f.data_cycles,
            s,
            e
        )?;
    }
    writeln!(t, "\n{} segments, {} sensors written:", r.segments.len(), r.sensors.len())?;
    writeln!(t, "{:<8} {:<40} {:<12} {:>5}", "computer", "sensor", "units", "bytes")?;
    for (c, s) in &r.sensors {
        writeln!(t, "{:<8} {:<40} {:<12} {:>5}", computer_name(*c), s.name, s.units, s.bytes)?;
    }
    print_stdout(&t)
}

/// A CSV cell: the shortest decimal that reads back to the same double; empty for none/NaN.
fn cell(out: &mut String, v: Option<f64>) {
    out.push(',');
    if let Some(v) = v.filter(|v| !v.is_nan()) {
        let _ = write!(out, "{v:?}");
    }
}

fn export(a: ExportArgs) -> Result<()> {
    let names: Vec<&str> = a.sensors.split(',').map(str::trim).filter(|s| !s.is_empty()).collect();
    if names.is_empty() {
        bail!("--sensors: give at least one sensor name");
    }
    if let Some(n) = names.iter().enumerate().find_map(|(i, n)| names[..i].contains(n).then_some(n)) {
        bail!("--sensors: {n} is listed twice");
    }
    let mut outputs = Outputs::plan(&[("--out", a.out.as_ref())])?;
    let mut m = Mission::open(&a.read.files, a.read.options())?;
    if let Some(p) = crate::common::reading_progress() {
        m.set_progress(p);
    }
    let mut csv = String::new();
    match &a.sync {
        None => {
            let rows = m.rows(&names)?;
            writeln!(csv, "time_s,{}", names.join(","))?;
            for (r, t) in rows.time.iter().enumerate() {
                write!(csv, "{t:?}")?;
                for v in &rows.cells[r * names.len()..(r + 1) * names.len()] {
                    cell(&mut csv, *v);
                }
                csv.push('\n');
            }
        }
        Some(s) => {
            let others: Vec<&str> = names.iter().copied().filter(|n| n != s).collect();
            let (base, cols) = m.sync(s, &others).with_context(|| format!("--sync {s}"))?;
            writeln!(csv, "time_s,{s}{}", others.iter().map(|n| format!(",{n}")).collect::<String>())?;
            for (i, t) in base.time.iter().enumerate() {
                write!(csv, "{t:?}")?;
                cell(&mut csv, Some(base.value[i]));
                for c in &cols {
                    cell(&mut csv, Some(c[i]));
                }
                csv.push('\n');
            }
        }
    }
    report_skipped(&m);
    match &a.out {
        Some(_) => {
            outputs.put("--out", csv.into_bytes());
            outputs.commit()
        }
        None => print_stdout(&csv),
    }
}
