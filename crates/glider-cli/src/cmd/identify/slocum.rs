//! `glider identify --model slocum`: the full Slocum model (rigid body, driven by the logged
//! pump and battery) identified on a real log by output error, with the per-sample trace, the
//! comparison of its pitch with the static relation, and a figure.
use super::Args;
use crate::cmd::flight_fit::log_from;
use crate::common::{Outputs, parse_list, print_json};
use crate::plot::{Format, PitchSeries, pitch_figure};
use anyhow::{Context, Result, bail};
use glider_flight::FlightLog;
use glider_flight::rigid::{
    Output, PerDiveReport, RigidConfig, RigidFit, RigidParam, RigidReport, SlocumVehicle, identify_rigid,
    identify_rigid_per_dive, trace_csv,
};
use lsq_solver::{LagWindow, LeastSquares};
use std::path::{Path, PathBuf};

/// The flags only the Slocum model reads.
#[derive(Debug, Clone, clap::Args)]
pub struct SlocumArgs {
    /// With --model slocum: shallow end of the depth window of the fitted samples (m, pressure
    /// in dbar taken as metres).
    #[arg(long, value_name = "M", default_value_t = 10.0)]
    pub(crate) min_depth: f64,
    /// With --model slocum: deep end of the depth window (m).
    #[arg(long, value_name = "M", default_value_t = 35.0)]
    pub(crate) max_depth: f64,
    /// With --model slocum: depth (m) above which the glider is not modelled; every stretch
    /// below it longer than 120 s is flown from the trim of its first sample.
    #[arg(long, value_name = "M", default_value_t = 0.5)]
    pub(crate) surface_depth: f64,
    /// With --model slocum: reference density (kg/m^3) of the observed depth p / (rho0 g), the
    /// steady fit's (flight-fit --rho0), so both compare with the same dh/dt.
    #[arg(long, value_name = "KG_M3", default_value_t = 1004.0)]
    pub(crate) rho0: f64,
    /// With --model slocum: take the ADCP speed through water (column u_adcp_m_s) from this CSV,
    /// matched to the log's samples by time_s (within 1 ms), e.g. when the log comes from --dbd.
    #[arg(long, value_name = "adcp.csv")]
    pub(crate) adcp: Option<PathBuf>,
    /// With --model slocum: `dive` also identifies every underwater stretch (a dive, surface to
    /// surface) on its own, and reports each dive's estimates and the spread of each parameter
    /// over the dives against its standard error (JSON key `per_dive`).
    #[arg(long, value_name = "dive", value_parser = ["dive"])]
    pub(crate) per: Option<String>,
    /// With --model slocum: the per-sample trace (CSV: time_s, pitch_observed_rad,
    /// pitch_model_rad, depth_observed_m, depth_model_m, speed_model_m_s, alpha_rad,
    /// w_model_m_s, w_water_m_s; model cells empty at the surface).
    #[arg(long, value_name = "trace.csv")]
    pub(crate) out: Option<PathBuf>,
    /// With --model slocum: the figure of the observed, modelled and static pitch (.svg or
    /// .png): the whole log and two close-ups (a battery move and an inflection).
    #[arg(long, value_name = "pitch.svg")]
    pub(crate) figure: Option<PathBuf>,
}

/// The ADCP speed of `path` joined to `log` by time stamp.
fn join_adcp(log: &mut FlightLog, path: &Path) -> Result<usize> {
    let series = glider_flight::read_adcp(path).with_context(|| "--adcp")?;
    let matched = log.join_adcp(&series);
    if matched == 0 {
        bail!("--adcp {}: none of its times matches a sample of the log (within 1 ms)", path.display());
    }
    Ok(matched)
}

/// Runs `glider identify --model slocum`.
pub fn run<S: LeastSquares + Sync>(a: &Args, solver: &S) -> Result<()> {
    let s = &a.slocum;
    if a.data.len() > 1 {
        bail!("--model slocum: give one --data log (or --dbd files), not {}", a.data.len());
    }
    if !a.schedule.is_empty() {
        bail!("--model slocum is driven by the logged pump and battery: --schedule does not apply");
    }
    let mut plan = Outputs::plan(&[
        ("--out", s.out.as_ref()),
        ("--figure", s.figure.as_ref()),
        ("--out-params", a.out_params.as_ref()),
    ])?;
    let figure_format = s.figure.as_ref().map(|p| Format::of("--figure", p)).transpose()?;
    let (mut log, log_report, name) = log_from(a.data.first().map(PathBuf::as_path), &a.columns, &a.dbd)?;
    // What the reader left out (empty cells, repeated stamps, clock steps) is said, not dropped
    // in silence.
    for line in log_report.notes() {
        eprintln!("warning: {name}: {line}");
    }
    if let Some(path) = &s.adcp {
        join_adcp(&mut log, path)?;
    }
    let vehicle = match &a.params.params {
        Some(p) => SlocumVehicle::from_path(p)?,
        None => SlocumVehicle::comet(),
    };
    let estimate = match &a.estimate {
        Some(text) => {
            text.split(',').map(|x| x.parse::<RigidParam>()).collect::<Result<Vec<_>, _>>().context("--estimate")?
        }
        None => RigidParam::DEFAULT.to_vec(),
    };
    let outputs = match a.observe.outputs.as_deref() {
        Some(text) => text.split(',').map(str::parse::<Output>).collect::<Result<Vec<_>, _>>().context("--outputs")?,
        None => RigidConfig::default().outputs,
    };
    let noise = a.noise.as_deref().map(|t| parse_list("--noise", t)).transpose()?;
    let config = RigidConfig {
        estimate,
        window: (s.min_depth, s.max_depth),
        surface_m: s.surface_depth,
        rho0: s.rho0,
        outputs,
        noise,
        max_iterations: a.max_iterations,
        lags: a.lags.map_or(LagWindow::Auto, LagWindow::Lags),
        ..RigidConfig::default()
    };
    let fit = identify_rigid(&log, &name, &vehicle, &config, solver)?;
    for w in &fit.warnings {
        eprintln!("warning: {w}");
    }
    let report = RigidReport::new(&fit, &log, &name);
    let per_dive = match s.per {
        Some(_) => Some(PerDiveReport::new(&identify_rigid_per_dive(&log, &name, &vehicle, &config, solver)?, &name)),
        None => None,
    };
    if s.out.is_some() {
        plan.put("--out", trace_csv(&fit, &log).into_bytes());
    }
    if let Some(format) = figure_format {
        let series = PitchSeries::new(&fit, &log, &report);
        plan.put("--figure", pitch_figure(format, &series, &format!("Pitch of the full Slocum model, {name}"))?);
    }
    if a.out_params.is_some() {
        plan.put("--out-params", fit.vehicle.to_toml_string().into_bytes());
    }
    plan.commit()?;
    if a.json {
        let mut value = serde_json::to_value(&report)?;
        if let Some(p) = &per_dive {
            value["per_dive"] = serde_json::to_value(p)?;
        }
        return print_json(&value);
    }
    print_table(&fit, &report, &name)?;
    match &per_dive {
        Some(p) => print_per_dive(p),
        None => Ok(()),
    }
}

fn print_per_dive(p: &PerDiveReport) -> Result<()> {
    outln!("Dive by dive ({} dives):", p.dives.len())?;
    let names: Vec<&str> = p.spread.iter().map(|s| s.name).collect();
    let mut head = format!("  {:>4} {:>7} {:>7}", "dive", "start h", "fitted");
    for n in &names {
        head.push_str(&format!(" {n:>14}"));
    }
    outln!("{head}  pitch rms deg")?;
    let t0 = p.dives.first().map_or(0.0, |d| d.time_s[0]);
    for d in &p.dives {
        let start = (d.time_s[0] - t0) / 3600.0;
        match (&d.report, &d.error) {
            (Some(r), _) => {
                let mut line =
                    format!("  {:>4} {:>7.2} {:>7}", d.dive, start, r.outputs.first().map_or(0, |o| o.samples));
                for e in &r.estimates {
                    line.push_str(&format!(" {:>14.6}", e.estimate));
                }
                let pitch = r.outputs.iter().find(|o| o.name == "pitch").map_or(f64::NAN, |o| o.rms.to_degrees());
                outln!("{line}  {pitch:.3}")?;
            }
            (None, e) => outln!("  {:>4} {:>7.2}  no fit: {}", d.dive, start, e.as_deref().unwrap_or("?"))?,
        }
    }
    for s in &p.spread {
        outln!(
            "  {:<16} mean {:>12.6}  sd over the dives {:>10.3e}  rms corrected std error {:>10.3e}  ({} dives)",
            s.name,
            s.mean,
            s.sd,
            s.std_error_corrected_rms,
            s.dives
        )?;
    }
    Ok(())
}

fn print_table(fit: &RigidFit, r: &RigidReport, name: &str) -> Result<()> {
    outln!(
        "Slocum model identified from {name} ({} samples, {} stretches flown, {} fitted in {}-{} m)",
        r.samples,
        r.stretches,
        r.outputs.first().map_or(0, |o| o.samples),
        r.window_m[0],
        r.window_m[1]
    )?;
    outln!("  {:<16} {:>14} {:>14} {:>14}  unit", "param", "estimate", "std error", "corrected")?;
    for e in &r.estimates {
        outln!(
            "  {:<16} {:>14.6} {:>14.3e} {:>14.3e}  {}",
            e.name,
            e.estimate,
            e.std_error,
            e.std_error_corrected,
            e.unit
        )?;
    }
    for o in &r.outputs {
        outln!("  {} residual rms {:.4e} {} ({} samples)", o.name, o.rms, o.unit, o.samples)?;
    }
    if let Some(c) = &r.pitch_comparison {
        outln!(
            "  pitch rms over {} flown samples with |pitch| > 11 deg: model {:.3} deg, static relation {:.3} deg \
             (in the window: {:.3} vs {:.3} deg)",
            c.samples,
            c.model_rms_deg,
            c.static_rms_deg,
            c.window_model_rms_deg,
            c.window_static_rms_deg
        )?;
    }
    if let Some(u) = &r.adcp {
        outln!(
            "  speed through water - ADCP: rms {:.4} m/s, mean {:+.4} m/s ({} samples)",
            u.rms_m_s,
            u.mean_m_s,
            u.samples
        )?;
    }
    if let Some(cd0) = r.steady_cd0 {
        outln!("  steady model on the same window: C_d0 {cd0:.6}")?;
    }
    outln!("  {} trials in {} noise rounds", fit.iterations, fit.rounds)?;
    Ok(())
}
