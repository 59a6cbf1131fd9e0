//! `glider flight-model`: applies an earlier calibration (the `[flight_model]` section that
//! `flight-fit --toml-out` writes) to another log: the flight along the whole mission, the
//! vertical water velocity, and how well the calibration explains the new log.
use super::flight_fit::{ColumnsArg, read_log, report_json};
use crate::common::{Outputs, print_json};
use crate::plot::{Format, flight_figure};
use anyhow::{Context, Result};
use glider_flight::{Calibration, FlightTrace, adcp_difference};
use serde_json::json;
use std::path::PathBuf;

/// Flags of `glider flight-model`.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Example:\n  glider flight-fit --data first.csv --toml-out fit.toml\n  glider flight-model --params fit.toml --data second.csv --out flight.csv"
)]
pub struct Args {
    /// The calibration: a TOML file with the (flight_model) section of `flight-fit --toml-out`
    /// (its `model` key chooses the steady or the dynamic model).
    #[arg(long, value_name = "fit.toml")]
    params: PathBuf,
    /// Flight log (the CSV of `flight-fit --data`).
    #[arg(long, value_name = "log.csv")]
    data: PathBuf,
    #[command(flatten)]
    columns: ColumnsArg,
    /// Write the flight along the whole log as CSV (the columns of `flight-fit --out`).
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Write the figure of `flight-fit --figure` (PNG or SVG by the name's extension).
    #[arg(long, value_name = "FILE")]
    figure: Option<PathBuf>,
    /// Print one JSON object instead of a summary.
    #[arg(long)]
    json: bool,
}

/// Runs the command.
pub fn run(a: Args) -> Result<()> {
    let format = a.figure.as_ref().map(|p| Format::of("--figure", p)).transpose()?;
    let mut outputs = Outputs::plan(&[("--out", a.out.as_ref()), ("--figure", a.figure.as_ref())])?;
    let shown = a.params.display().to_string();
    let text = ballast_actuator::read_text(&a.params).with_context(|| format!("{shown}: cannot read"))?;
    let c = Calibration::from_toml_str(&text, &shown)?;
    let (log, report) = read_log(&a.data, &a.columns)?;
    let set_of = vec![0; log.len()];
    let tr = FlightTrace::flown(
        &c.model,
        &log,
        (std::slice::from_ref(&c.params), &set_of),
        c.rho0,
        (c.min_depth, c.max_depth),
    )
    .with_context(|| a.data.display().to_string())?;
    let window: Vec<usize> = (0..log.len()).filter(|&i| tr.in_window[i] && tr.w_observed[i].is_finite()).collect();
    let rms = (window.iter().map(|&i| tr.w_water(i).powi(2)).sum::<f64>() / window.len().max(1) as f64).sqrt();
    let speeds: Vec<f64> = window.iter().map(|&i| tr.speed[i]).collect();
    let adcp = adcp_difference(&log, &window, &speeds);
    if a.out.is_some() {
        outputs.put("--out", tr.to_csv().into_bytes());
    }
    if let Some(f) = format {
        let title = format!("Flight model of {} applied to {}", shown, a.data.display());
        outputs.put("--figure", flight_figure(f, &tr, log.u_adcp_m_s.as_deref(), &title)?);
    }
    outputs.commit()?;
    let rms = (!window.is_empty()).then_some(rms);
    if a.json {
        return print_json(&json!({
            "samples": log.len(),
            "samples_in_window": window.len(),
            "rms_vertical_speed": rms,
            "adcp": adcp.map(|c| json!({ "rms": c.rms, "bias": c.bias, "samples": c.samples })),
            "log": report_json(&report),
        }));
    }
    outln!(
        "flight-model {} on {} ({} samples, {} in {}..{} m)",
        shown,
        a.data.display(),
        log.len(),
        window.len(),
        c.min_depth,
        c.max_depth
    )?;
    for line in report.notes() {
        outln!("  log: {line}")?;
    }
    match rms {
        Some(r) => outln!("  rms w - dh/dt in the window {r:.6} m/s")?,
        None => outln!("  no sample in the depth window")?,
    }
    if let Some(c) = adcp {
        outln!("  U - U_adcp   rms {:.6} m/s, bias {:+.6} m/s ({} samples)", c.rms, c.bias, c.samples)?;
    }
    Ok(())
}
