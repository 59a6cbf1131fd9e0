//! `glider dbd`: what Slocum binary files hold (`info`) and their sensors as CSV (`export`).
use crate::common::{Outputs, print_json, print_stdout};
use anyhow::{Context, Result, bail};
use serde_json::json;
use slocum_dbd::{Computer, DbdFile, Mission, ReadOptions};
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

/// Warnings for files left out, one line each, on stderr (the data stays on stdout).
pub fn report_skipped(m: &Mission) {
    for e in m.skipped() {
        eprintln!("warning: left out: {e}");
    }
}

fn info(a: InfoArgs) -> Result<()> {
    let options = a.read.options();
    let m = Mission::open(&a.read.files, options.clone())?;
    let mut files = Vec::new();
    let mut bad: Vec<String> = m.skipped().iter().map(|e| e.to_string()).collect();
    for f in m.files() {
        let span = DbdFile::open(&f.path, options.cache_dir.as_deref())
            .and_then(|opened| opened.time_span(options.keep_initial_cycle));
        match span {
            Ok((span, cycles)) => files.push((f, span, cycles)),
            Err(e) if options.skip_bad_files => bad.push(e.to_string()),
            Err(e) => return Err(e.into()),
        }
    }
    // Sensors written by any file, by computer, in list order.
    let mut sensors: Vec<(Computer, &slocum_dbd::Sensor)> = Vec::new();
    for f in m.files() {
        for &i in &f.sensors.cycle {
            let s = &f.sensors.sensors[i];
            if !sensors.iter().any(|(c, t)| *c == f.kind.computer && t.name == s.name) {
                sensors.push((f.kind.computer, s));
            }
        }
    }
    let computer = |c: Computer| match c {
        Computer::Flight => "flight",
        Computer::Science => "science",
    };
    if a.json {
        let files_json: Vec<_> = files
            .iter()
            .map(|(f, span, cycles)| {
                json!({
                    "file": f.path.display().to_string(),
                    "computer": computer(f.kind.computer),
                    "compressed": f.kind.compressed,
                    "segment": f.header.full_filename,
                    "the8x3_filename": f.header.the8x3_filename,
                    "mission": f.header.mission_name,
                    "fileopen_time": f.header.fileopen_time,
                    "sensor_list_crc": f.header.sensor_list_crc,
                    "sensors_per_cycle": f.header.sensors_per_cycle,
                    "data_cycles": cycles,
                    "start_s": span.map(|s| s.0),
                    "end_s": span.map(|s| s.1),
                })
            })
            .collect();
        let segments: Vec<_> = m
            .segments()
            .iter()
            .map(|s| {
                let names =
                    |ix: &[usize]| ix.iter().map(|&i| m.files()[i].path.display().to_string()).collect::<Vec<_>>();
                json!({"segment": s.name, "flight": names(&s.flight), "science": names(&s.science)})
            })
            .collect();
        let sensors_json: Vec<_> = sensors
            .iter()
            .map(|(c, s)| json!({"name": s.name, "units": s.units, "bytes": s.bytes, "computer": computer(*c)}))
            .collect();
        return print_json(
            &json!({"files": files_json, "segments": segments, "sensors": sensors_json, "skipped": bad}),
        );
    }
    for e in &bad {
        eprintln!("warning: left out: {e}");
    }
    let mut t = String::new();
    writeln!(
        t,
        "{:<40} {:<8} {:<24} {:>8} {:>18} {:>18}",
        "file", "computer", "segment", "cycles", "start_s", "end_s"
    )?;
    for (f, span, cycles) in &files {
        let (s, e) =
            span.map_or((String::from("-"), String::from("-")), |(s, e)| (format!("{s:.3}"), format!("{e:.3}")));
        writeln!(
            t,
            "{:<40} {:<8} {:<24} {:>8} {:>18} {:>18}",
            f.path.display(),
            computer(f.kind.computer),
            f.header.full_filename,
            cycles,
            s,
            e
        )?;
    }
    writeln!(t, "\n{} segments, {} sensors written:", m.segments().len(), sensors.len())?;
    writeln!(t, "{:<8} {:<40} {:<12} {:>5}", "computer", "sensor", "units", "bytes")?;
    for (c, s) in &sensors {
        writeln!(t, "{:<8} {:<40} {:<12} {:>5}", computer(*c), s.name, s.units, s.bytes)?;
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
