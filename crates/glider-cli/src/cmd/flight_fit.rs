//! `glider flight-fit`: steady-state flight-model calibration of a real glider log
//! (Merckelbach et al. 2019, as gliderflight implements it), its K form and a figure.
use crate::common::{Outputs, print_json};
use anyhow::{Context, Result, bail};
use lsq_ident::NalgebraSvd;
use lsq_ident::flight::{
    FitConfig, FlightFit, FlightLog, FlightParam, FlightParams, FlightReport, KForm, calibrate, trace,
};
use std::fmt::Write;
use std::path::PathBuf;

/// Flags of `glider flight-fit`.
#[derive(Debug, clap::Args)]
#[command(
    allow_negative_numbers = true,
    after_help = "Example (the published comet reference fit):\n  glider flight-fit --data comet-2016-174.csv --fit cd0,mg --min-depth 10 --max-depth 35 \\\n    --rho0 1004 --set ah=3.8,cd1=10.5 --initial mg=70,vg=0.0697211155,cd0=0.15 --json"
)]
pub struct Args {
    /// Flight log (CSV: time_s,pressure_bar,pitch_rad,buoyancy_change_cc,density_kg_m3, optional
    /// u_adcp_m_s; extra columns allowed).
    #[arg(long, value_name = "log.csv")]
    data: PathBuf,
    /// Parameters to fit (comma separated; any of cd0, cd1, ah, mg, vg, epsilon).
    #[arg(long, value_name = "LIST", default_value = "cd0,mg")]
    fit: String,
    /// Shallow end of the depth window [m] (pressure in dbar taken as metres).
    #[arg(long, value_name = "M", default_value_t = 10.0)]
    min_depth: f64,
    /// Deep end of the depth window [m].
    #[arg(long, value_name = "M", default_value_t = 35.0)]
    max_depth: f64,
    /// Density converting pressure into depth rate [kg/m^3].
    #[arg(long, value_name = "RHO", default_value_t = 1004.0)]
    rho0: f64,
    /// Fixed values (name=value, comma separated; cd0, cd1, ah, mg, vg [m^3], epsilon [1/Pa],
    /// s [m^2], ar, sweep [deg]); gliderflight's defaults otherwise.
    #[arg(long, value_name = "LIST")]
    set: Option<String>,
    /// Starting values of the fitted parameters, or values of others as with --set (same syntax;
    /// default cd0=0.15, mg=70, vg=70/1004).
    #[arg(long, value_name = "LIST")]
    initial: Option<String>,
    /// Also fit the speed through water to the u_adcp_m_s column, with this weight per sample
    /// relative to the vertical-speed residuals.
    #[arg(long, value_name = "W")]
    adcp_weight: Option<f64>,
    /// Write the fit as a [hydrodynamics] section (K form at rho0) to this file.
    #[arg(long, value_name = "FILE")]
    toml_out: Option<PathBuf>,
    /// K_M0 and K_M written into the TOML section (not identified by this fit) [kg, kg/rad].
    #[arg(long, value_name = "KM0,KM", default_value = "0,-100", allow_hyphen_values = true)]
    moment: String,
    /// Write a two-panel SVG figure (w observed and modelled against time; U against ADCP).
    #[arg(long, value_name = "FILE")]
    svg: Option<PathBuf>,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    json: bool,
}

/// Applies `name=value,...` to `p`. `--set` names constants that are not fitted; `--initial`
/// gives starting values (and, for constants not fitted, their values, as the documented
/// `--initial mg=70,vg=0.0697,cd0=0.15` with `--fit cd0,mg` does). A name given twice, or a
/// fitted constant given to `--set`, is an error.
fn assignments(flag: &str, text: &str, fit: &[FlightParam], p: &mut FlightParams) -> Result<()> {
    let mut seen: Vec<FlightParam> = Vec::new();
    for item in text.split(',').filter(|s| !s.trim().is_empty()) {
        let (name, value) = item.split_once('=').with_context(|| format!("{flag}: `{item}` is not name=value"))?;
        let q: FlightParam = name.trim().parse().with_context(|| flag.to_string())?;
        let v: f64 = value.trim().parse().with_context(|| format!("{flag}: `{value}` is not a number"))?;
        if seen.contains(&q) {
            bail!("{flag}: {} is given twice", q.name());
        }
        seen.push(q);
        if flag == "--set" && fit.contains(&q) {
            bail!("--set {}: {} is fitted (--fit); give its starting value with --initial", q.name(), q.name());
        }
        p.set(q, v).with_context(|| flag.to_string())?;
    }
    Ok(())
}

/// Runs the command.
pub fn run(a: Args) -> Result<()> {
    let mut outputs = Outputs::plan(&[("--toml-out", a.toml_out.as_ref()), ("--svg", a.svg.as_ref())])?;
    let log = FlightLog::from_path(&a.data)?;
    let fit: Vec<FlightParam> =
        a.fit.split(',').map(|s| s.trim().parse::<FlightParam>().context("--fit")).collect::<Result<_>>()?;
    if let Some(q) = fit.iter().enumerate().find_map(|(i, q)| fit[..i].contains(q).then_some(q)) {
        bail!("--fit: {} is listed twice", q.name());
    }
    let mut initial = FlightParams::default();
    if let Some(s) = &a.set {
        assignments("--set", s, &fit, &mut initial)?;
    }
    if let Some(s) = &a.initial {
        assignments("--initial", s, &fit, &mut initial)?;
    }
    let moment: Vec<f64> = a
        .moment
        .split(',')
        .map(|s| s.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .context("--moment: expected two numbers KM0,KM")?;
    let [k_m0, k_m] = moment[..] else { bail!("--moment: expected two numbers KM0,KM, got {}", moment.len()) };
    let config = FitConfig {
        fit,
        initial,
        min_depth: a.min_depth,
        max_depth: a.max_depth,
        rho0: a.rho0,
        adcp_weight: a.adcp_weight,
        max_iterations: 200,
    };
    let result = calibrate(&log, &config, &NalgebraSvd::new()).with_context(|| a.data.display().to_string())?;
    let k = KForm::from_params(&result.params, a.rho0);
    if a.toml_out.is_some() {
        let origin = std::env::args().skip(1).collect::<Vec<_>>().join(" ").replace(['\n', '\r'], " ");
        outputs.put("--toml-out", k.to_toml_section(k_m0, k_m, &format!("glider {origin}")).into_bytes());
    }
    if a.svg.is_some() {
        outputs.put("--svg", figure(&log, &result, &config).into_bytes());
    }
    outputs.commit()?;
    let notes = result.identifiability_notes();
    if a.json {
        return print_json(&serde_json::to_value(FlightReport::new(&result, &k))?);
    }
    outln!(
        "flight-fit of {} ({} samples in {}..{} m)",
        a.data.display(),
        result.samples_used,
        a.min_depth,
        a.max_depth
    )?;
    for ((q, v), s) in result.names.iter().zip(&result.values).zip(&result.std_error) {
        outln!("  {:<10} {v:>14.6} +- {s:.3e}", q.name())?;
    }
    outln!("  rms w misfit {:.6} m/s", result.rms_vertical_speed)?;
    if let Some(c) = result.adcp {
        outln!("  U - U_adcp   rms {:.6} m/s, bias {:+.6} m/s ({} samples)", c.rms, c.bias, c.samples)?;
    }
    outln!("  K form at rho0 = {}: k_l = {:.4}, k_d0 = {:.4}, k_d = {:.4}", a.rho0, k.k_l, k.k_d0, k.k_d)?;
    for n in notes {
        outln!("  note: {n}")?;
    }
    Ok(())
}

/// The hand-written two-panel SVG.
fn figure(log: &FlightLog, fit: &FlightFit, config: &FitConfig) -> String {
    let tr = trace(log, &fit.params, config);
    let t0 = tr.time_s[0];
    let hours: Vec<f64> = tr.time_s.iter().map(|t| (t - t0) / 3600.0).collect();
    let (w, h, pad) = (1000.0, 420.0, 60.0);
    let mut s = String::new();
    let _ = writeln!(
        s,
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="{}" height="{h}" font-family="sans-serif" font-size="12">"##,
        w + 460.0
    );
    let _ = writeln!(s, r##"<rect width="100%" height="100%" fill="white"/>"##);
    // Panel 1: w against time.
    let (tmax, wlim) = (hours.last().copied().unwrap_or(1.0), 0.35);
    let px = |x: f64| pad + x / tmax * (w - 2.0 * pad);
    let py = |y: f64| h / 2.0 - y / wlim * (h / 2.0 - pad);
    panel_axes(&mut s, pad, w - pad, pad, h - pad);
    let _ = writeln!(s, r##"<line x1="{pad}" y1="{}" x2="{}" y2="{}" stroke="#ccc"/>"##, py(0.0), w - pad, py(0.0));
    for (series, colour) in [(&tr.w_observed, "#1f77b4"), (&tr.w_model, "#d62728")] {
        let mut d = String::new();
        for (i, v) in series.iter().enumerate() {
            if v.is_finite() {
                let _ = write!(
                    d,
                    "{}{:.1},{:.1} ",
                    if d.is_empty() { "M" } else { "L" },
                    px(hours[i]),
                    py(v.clamp(-wlim, wlim))
                );
            }
        }
        let _ = writeln!(s, r##"<path d="{d}" fill="none" stroke="{colour}" stroke-width="0.6"/>"##);
    }
    for k in 0..=4 {
        let x = tmax * k as f64 / 4.0;
        let _ = writeln!(s, r##"<text x="{:.1}" y="{}" text-anchor="middle">{x:.1}</text>"##, px(x), h - pad + 16.0);
    }
    for v in [-0.3, -0.15, 0.0, 0.15, 0.3] {
        let _ = writeln!(s, r##"<text x="{}" y="{:.1}" text-anchor="end">{v:.2}</text>"##, pad - 4.0, py(v) + 4.0);
    }
    let _ = writeln!(s, r##"<text x="{}" y="{}" text-anchor="middle">time since start [h]</text>"##, w / 2.0, h - 18.0);
    let _ = writeln!(
        s,
        r##"<text x="16" y="{}" transform="rotate(-90 16 {})" text-anchor="middle">vertical speed w [m/s]</text>"##,
        h / 2.0,
        h / 2.0
    );
    let _ = writeln!(
        s,
        r##"<text x="{pad}" y="30"><tspan fill="#1f77b4">observed dh/dt</tspan>  <tspan fill="#d62728">modelled w</tspan>  (rms misfit {:.4} m/s in {}..{} m)</text>"##,
        fit.rms_vertical_speed, config.min_depth, config.max_depth
    );
    // Panel 2: modelled U against ADCP U, with the 1:1 line.
    let (x0, x1, y0, y1, ulim) = (w + 60.0, w + 420.0, pad, h - pad, 0.6);
    panel_axes(&mut s, x0, x1, y0, y1);
    let qx = |u: f64| x0 + u / ulim * (x1 - x0);
    let qy = |u: f64| y1 - u / ulim * (y1 - y0);
    let _ = writeln!(
        s,
        r##"<line x1="{}" y1="{}" x2="{}" y2="{}" stroke="#666" stroke-dasharray="4 3"/>"##,
        qx(0.0),
        qy(0.0),
        qx(ulim),
        qy(ulim)
    );
    if let Some(u) = &log.u_adcp_m_s {
        for (i, ua) in u.iter().enumerate() {
            if let Some(ua) = ua
                && tr.in_window[i]
            {
                let _ = writeln!(
                    s,
                    r##"<circle cx="{:.1}" cy="{:.1}" r="1" fill="#2ca02c" fill-opacity="0.4"/>"##,
                    qx(ua.min(ulim)),
                    qy(tr.speed[i].min(ulim))
                );
            }
        }
    }
    for v in [0.0, 0.2, 0.4, 0.6] {
        let _ = writeln!(s, r##"<text x="{:.1}" y="{}" text-anchor="middle">{v:.1}</text>"##, qx(v), y1 + 16.0);
        let _ = writeln!(s, r##"<text x="{}" y="{:.1}" text-anchor="end">{v:.1}</text>"##, x0 - 4.0, qy(v) + 4.0);
    }
    let _ = writeln!(
        s,
        r##"<text x="{}" y="{}" text-anchor="middle">ADCP speed through water [m/s]</text>"##,
        (x0 + x1) / 2.0,
        h - 18.0
    );
    let _ = writeln!(
        s,
        r##"<text x="{}" y="{}" transform="rotate(-90 {} {})" text-anchor="middle">modelled speed U [m/s]</text>"##,
        x0 - 36.0,
        h / 2.0,
        x0 - 36.0,
        h / 2.0
    );
    if let Some(c) = fit.adcp {
        let _ = writeln!(
            s,
            r##"<text x="{x0}" y="30">U - U_adcp: rms {:.4} m/s, bias {:+.4} m/s ({} samples, 1:1 dashed)</text>"##,
            c.rms, c.bias, c.samples
        );
    }
    s.push_str("</svg>\n");
    s
}

fn panel_axes(s: &mut String, x0: f64, x1: f64, y0: f64, y1: f64) {
    let _ = writeln!(
        s,
        r##"<rect x="{x0}" y="{y0}" width="{}" height="{}" fill="none" stroke="black"/>"##,
        x1 - x0,
        y1 - y0
    );
}
