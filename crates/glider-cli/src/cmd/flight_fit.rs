//! `glider flight-fit`: steady-state flight-model calibration of a real glider log
//! (Merckelbach et al. 2019, as gliderflight implements it), per dive or per period if asked,
//! its K form, the flight along the mission and figures.
//!
//! The log comes from one function, [`read_log`] (CSV path -> log and its report): another
//! source (the glider's binary files) replaces it there.
use crate::common::{Outputs, print_json};
use crate::plot::{Format, flight_figure, segment_figure};
use anyhow::{Context, Result, bail};
use glider_flight::profiles::{ProfileRule, Split};
use glider_flight::{
    Calibration, ChoiceError, ColumnMap, DynamicSettings, FitConfig, FlightFit, FlightLog, FlightParam, FlightParams,
    FlightReport, FlightTrace, KForm, LogReport, SlocumFlight, calibrate_segments_with, calibrate_with,
};
use lsq_solver::NalgebraSvd;
use serde_json::{Map, Value, json};
use std::path::{Path, PathBuf};

/// Flags of `glider flight-fit`.
#[derive(Debug, clap::Args)]
#[command(
    allow_negative_numbers = true,
    after_help = "Example (the published comet reference fit):\n  glider flight-fit --data crates/glider-flight/tests/data/comet-2016-174/comet-2016-174.csv \\\n    --fit cd0,mg --min-depth 10 --max-depth 35 \\\n    --rho0 1004 --set ah=3.8,cd1=10.5 --initial mg=70,vg=0.0697211155,cd0=0.15 --json\nPer dive (C_d0 shared, V_g per dive and its climb):\n  glider flight-fit --data crates/glider-flight/tests/data/comet-2016-174/comet-2016-174.csv \\\n    --fit cd0 --per profile --set ah=3.8,cd1=10.5 --json\nFrom the raw Slocum files in one step:\n  glider flight-fit --dbd tests/data/comet-2016-174/dbd/*.[de]bd --cache-dir tests/data/comet-2016-174/dbd/cache \\\n    --lon 15 --lat 54 --pitch-scale 0.86 --pitch-offset -0.004 --fit cd0,mg --min-depth 10 --max-depth 35 \\\n    --rho0 1004 --set ah=3.8,cd1=10.5 --initial mg=70,vg=0.0697211155,cd0=0.15"
)]
pub struct Args {
    /// Flight log (CSV: time_s,pressure_bar,pitch_rad,buoyancy_change_cc,density_kg_m3, optional
    /// u_adcp_m_s and battery_position_m (m); extra columns allowed; quoted headers and a UTF-8
    /// byte-order mark are fine; samples with empty or NaN cells are left out and counted).
    #[arg(long, value_name = "log.csv", required_unless_present = "dbd")]
    data: Option<PathBuf>,
    #[command(flatten)]
    columns: ColumnsArg,
    #[command(flatten)]
    dbd: DbdArg,
    #[command(flatten)]
    model: ModelArgs,
    /// Parameters to fit (comma separated; any of cd0, cd1, ah, mg, vg, epsilon).
    #[arg(long, value_name = "LIST", default_value = "cd0,mg")]
    fit: String,
    /// Shallow end of the depth window (m) (pressure in dbar taken as metres).
    #[arg(long, value_name = "M", default_value_t = 10.0)]
    min_depth: f64,
    /// Deep end of the depth window (m).
    #[arg(long, value_name = "M", default_value_t = 35.0)]
    max_depth: f64,
    /// Density converting pressure into depth rate [kg/m^3].
    #[arg(long, value_name = "RHO", default_value_t = 1004.0)]
    rho0: f64,
    /// Fixed values (name=value, comma separated; cd0, cd1, ah, mg, vg [m^3], epsilon [1/Pa],
    /// s [m^2], ar, sweep (deg)); gliderflight's defaults otherwise.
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
    /// Fit --per-param separately per segment, the --fit parameters shared: `profile` (one
    /// segment per dive with the climb after it, found from the pressure) or `hours:N`
    /// (consecutive periods of N hours).
    #[arg(long, value_name = "profile|hours:N")]
    per: Option<String>,
    /// The parameter fitted per segment with --per (vg or mg; not also in --fit).
    #[arg(long, value_name = "NAME", default_value = "vg")]
    per_param: String,
    #[command(flatten)]
    profile_rule: ProfileRuleArgs,
    /// Write the fit as a (hydrodynamics) section (K form at rho0) and a (flight_model) section
    /// (every constant, read back by `glider flight-model --params`) to this file.
    #[arg(long, value_name = "FILE")]
    toml_out: Option<PathBuf>,
    /// K_M0 and K_M written into the TOML section (not identified by this fit) [kg, kg/rad].
    #[arg(long, value_name = "KM0,KM", default_value = "0,-100", allow_hyphen_values = true)]
    moment: String,
    /// Write the flight along the whole log as CSV (time_s, pitch_rad, alpha_rad, speed_m_s,
    /// horizontal_speed_m_s, w_model_m_s, w_observed_m_s, w_water_m_s, in_window).
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Write the figure (w observed and modelled along the mission and over one hour, U against
    /// the ADCP's) as PNG or SVG, by the name's extension.
    #[arg(long, value_name = "FILE")]
    figure: Option<PathBuf>,
    /// Write the same figure as SVG.
    #[arg(long, value_name = "FILE")]
    svg: Option<PathBuf>,
    /// With --per: write the per-segment estimates with their standard errors as PNG or SVG.
    #[arg(long, value_name = "FILE")]
    segment_figure: Option<PathBuf>,
    /// With --per: write the per-segment table as CSV (segment, start_s, end_s, samples, the
    /// per-segment constant and its standard error, the shared constants and theirs, rms_w_m_s).
    #[arg(long, value_name = "segments.csv")]
    segments_out: Option<PathBuf>,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    json: bool,
}

/// `--model` and the dynamic model's settings.
#[derive(Debug, Clone, clap::Args)]
pub struct ModelArgs {
    /// The flight model: `steady` (the steady state of every sample) or `dynamic` (the
    /// glider's and its added masses accelerated by the forces, forced by the logged pitch,
    /// pump, density and pressure and integrated along the log: gliderflight's
    /// DynamicCalibrate).
    #[arg(long, value_name = "steady|dynamic", default_value = "steady")]
    model: String,
    /// With --model dynamic: added mass along the hull, as a fraction of the glider's mass
    /// (default 0.2).
    #[arg(long, value_name = "K")]
    k1: Option<f64>,
    /// With --model dynamic: added mass across the hull, as a fraction of the glider's mass
    /// (default 0.92).
    #[arg(long, value_name = "K")]
    k2: Option<f64>,
    /// With --model dynamic: integrate by RK4 with steps of at most this many seconds
    /// (default: the adaptive Dormand-Prince 5(4) integrator, tolerances 1e-6 relative and
    /// 1e-8 m/s).
    #[arg(long, value_name = "S")]
    dt: Option<f64>,
    /// With --model dynamic: depth (m, pressure in dbar) above which the glider is held at
    /// rest (default 0.5).
    #[arg(long, value_name = "M")]
    surface_depth: Option<f64>,
}

impl ModelArgs {
    /// The chosen model, its settings checked; a dynamic setting with the steady model is an
    /// error.
    pub fn model(&self) -> Result<SlocumFlight> {
        let settings = DynamicSettings { k1: self.k1, k2: self.k2, dt: self.dt, surface_depth: self.surface_depth };
        SlocumFlight::choose(&self.model, settings).map_err(|e| match e {
            ChoiceError::Unknown(m) => anyhow::anyhow!("--model {m}: expected steady or dynamic"),
            ChoiceError::SteadySetting(s) => {
                anyhow::anyhow!("--{} is a setting of the dynamic model: add --model dynamic", s.replace('_', "-"))
            }
            ChoiceError::Invalid(e) => anyhow::Error::new(e).context("--model dynamic"),
        })
    }
}

/// `--columns`: the log's column names when they are not the canonical ones.
#[derive(Debug, Clone, clap::Args)]
pub struct ColumnsArg {
    /// Column names of the log when they differ from the canonical ones (name=column, comma
    /// separated; the names are those of the required columns, u_adcp_m_s and
    /// battery_position_m), e.g.
    /// time_s=sci_m_present_time,pressure_bar=sci_water_pressure,pitch_rad=m_pitch
    #[arg(long, value_name = "MAP")]
    columns: Option<String>,
}

/// `--dbd`: the log made from Slocum binary files by the recipe of `glider flight-log`.
#[derive(Debug, Clone, clap::Args)]
pub struct DbdArg {
    /// Slocum binary files (flight and science, any kind) to make the log from, instead of
    /// --data, as `glider flight-log` does.
    #[arg(long, value_name = "FILE", num_args = 1.., conflicts_with_all = ["data", "columns"])]
    dbd: Vec<PathBuf>,
    /// With --dbd: folder of the sensor-list cache files (`<crc>.cac`).
    #[arg(long, value_name = "DIR", requires = "dbd")]
    cache_dir: Option<PathBuf>,
    /// With --dbd: longitude of the deployment (deg E), for Absolute Salinity.
    #[arg(long, value_name = "DEG", requires = "dbd", allow_hyphen_values = true)]
    lon: Option<f64>,
    /// With --dbd: latitude of the deployment (deg N).
    #[arg(long, value_name = "DEG", requires = "dbd", allow_hyphen_values = true)]
    lat: Option<f64>,
    /// With --dbd: pitch correction, pitch_rad = scale m_pitch + offset (default 1).
    #[arg(long, value_name = "K", requires = "dbd")]
    pitch_scale: Option<f64>,
    /// With --dbd: pitch correction offset (rad, default 0).
    #[arg(long, value_name = "RAD", requires = "dbd", allow_hyphen_values = true)]
    pitch_offset: Option<f64>,
    /// With --dbd: engine sensor (default: m_ballast_pumped or m_de_oil_vol, whichever changes).
    #[arg(long, value_name = "SENSOR", requires = "dbd")]
    engine: Option<String>,
    /// With --dbd: leave out files that cannot be read (reported) instead of stopping.
    #[arg(long, requires = "dbd")]
    skip_bad_files: bool,
}

impl DbdArg {
    /// Whether no `--dbd` file was given.
    pub(crate) fn is_empty(&self) -> bool {
        self.dbd.is_empty()
    }
}

/// The log of `--data` or of `--dbd`, what its reader repaired, and its name for messages.
fn source_log(a: &Args) -> Result<(FlightLog, LogReport, String)> {
    log_from(a.data.as_deref(), &a.columns, &a.dbd)
}

/// The log of a CSV file `data` read through `columns`, or else of the `--dbd` files.
pub(crate) fn log_from(
    data: Option<&Path>,
    columns: &ColumnsArg,
    d: &DbdArg,
) -> Result<(FlightLog, LogReport, String)> {
    if let Some(data) = data {
        let (log, report) = read_log(data, columns)?;
        return Ok((log, report, data.display().to_string()));
    }
    let (Some(lon), Some(lat)) = (d.lon, d.lat) else {
        anyhow::bail!("--dbd needs --lon and --lat (the deployment's position, for Absolute Salinity)");
    };
    let mut options = slocum_log::LogOptions::at(lon, lat);
    options.read.cache_dir = d.cache_dir.clone();
    options.read.skip_bad_files = d.skip_bad_files;
    options.pitch_scale = d.pitch_scale.unwrap_or(1.0);
    options.pitch_offset = d.pitch_offset.unwrap_or(0.0);
    options.engine = d.engine.clone();
    let table = slocum_log::build_log_with_progress(&d.dbd, &options, crate::common::reading_progress())
        .context("--dbd flight log")?;
    for e in &table.skipped_files {
        eprintln!("warning: left out {e}");
    }
    for w in table.warnings() {
        eprintln!("warning: {w}");
    }
    let name = format!("the {} --dbd files", d.dbd.len());
    let (log, report) = FlightLog::read(table.to_csv().as_bytes(), &name, &ColumnMap::default())?;
    Ok((log, report, name))
}

/// The thresholds of profile detection (`--per profile`).
#[derive(Debug, Clone, clap::Args)]
struct ProfileRuleArgs {
    /// Reversal of depth that makes a turning point (m).
    #[arg(long, value_name = "M", default_value_t = ProfileRule::default().hysteresis_m)]
    profile_hysteresis: f64,
    /// Least depth range of a dive or climb (m).
    #[arg(long, value_name = "M", default_value_t = ProfileRule::default().min_range_m)]
    profile_min_range: f64,
    /// Least duration of a dive or climb (s).
    #[arg(long, value_name = "S", default_value_t = ProfileRule::default().min_duration_s)]
    profile_min_duration: f64,
}

/// Reads the flight log of `data` through the column map: the one source of the log.
pub fn read_log(data: &Path, columns: &ColumnsArg) -> Result<(FlightLog, LogReport)> {
    let map = match &columns.columns {
        Some(text) => ColumnMap::parse(text).context("--columns")?,
        None => ColumnMap::default(),
    };
    Ok(FlightLog::read_path(data, &map)?)
}

/// What the reader left out, for the JSON.
pub fn report_json(r: &LogReport) -> Value {
    let missing: Map<String, Value> = r.missing.iter().map(|(c, n)| (c.clone(), json!(n))).collect();
    let steps: Vec<Value> = r
        .clock_steps
        .iter()
        .map(|s| json!({ "line": s.line, "before_s": s.before_s, "after_s": s.after_s, "removed": s.removed }))
        .collect();
    json!({
        "rows": r.rows, "samples": r.samples, "missing_values": missing,
        "missing_total": r.missing_total(), "duplicate_times": r.duplicate_times, "clock_steps": steps,
    })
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

/// A finite number, or an error naming the flag and the range.
fn finite(flag: &str, v: f64, ok: bool, range: &str) -> Result<f64> {
    if v.is_finite() && ok { Ok(v) } else { bail!("{flag} {v}: must be {range}") }
}

/// How the log is split for a per-segment fit: `--per` with the profile rule's flags.
fn parse_per(text: &str, rule: &ProfileRuleArgs) -> Result<Split> {
    let rule = ProfileRule {
        hysteresis_m: finite("--profile-hysteresis", rule.profile_hysteresis, rule.profile_hysteresis > 0.0, "> 0 m")?,
        min_range_m: finite("--profile-min-range", rule.profile_min_range, rule.profile_min_range >= 0.0, ">= 0 m")?,
        min_duration_s: finite(
            "--profile-min-duration",
            rule.profile_min_duration,
            rule.profile_min_duration >= 0.0,
            ">= 0 s",
        )?,
    };
    Split::parse(text, rule).map_err(|e| anyhow::anyhow!("--per {e}"))
}

/// Runs the command.
pub fn run(a: Args) -> Result<()> {
    // Every number and every output path is checked before the log is read or a file written.
    let figure_format = a.figure.as_ref().map(|p| Format::of("--figure", p)).transpose()?;
    let segment_format = a.segment_figure.as_ref().map(|p| Format::of("--segment-figure", p)).transpose()?;
    let outputs = Outputs::plan(&[
        ("--toml-out", a.toml_out.as_ref()),
        ("--out", a.out.as_ref()),
        ("--figure", a.figure.as_ref()),
        ("--svg", a.svg.as_ref()),
        ("--segment-figure", a.segment_figure.as_ref()),
        ("--segments-out", a.segments_out.as_ref()),
    ])?;
    let moment: Vec<f64> = a
        .moment
        .split(',')
        .map(|s| s.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .context("--moment: expected two numbers KM0,KM")?;
    let [k_m0, k_m] = moment[..] else { bail!("--moment: expected two numbers KM0,KM, got {}", moment.len()) };
    if !(k_m0.is_finite() && k_m.is_finite()) {
        bail!("--moment {k_m0},{k_m}: K_M0 and K_M must be finite numbers");
    }
    finite("--min-depth", a.min_depth, true, "a finite depth in m")?;
    finite("--max-depth", a.max_depth, a.max_depth > a.min_depth, "finite and above --min-depth")?;
    finite("--rho0", a.rho0, a.rho0 > 0.0, "> 0 kg/m^3")?;
    if let Some(w) = a.adcp_weight {
        finite("--adcp-weight", w, w > 0.0, "> 0")?;
    }
    let fit: Vec<FlightParam> =
        a.fit.split(',').map(|s| s.trim().parse::<FlightParam>().context("--fit")).collect::<Result<_>>()?;
    if let Some(q) = fit.iter().enumerate().find_map(|(i, q)| fit[..i].contains(q).then_some(q)) {
        bail!("--fit: {} is listed twice", q.name());
    }
    let per = a.per.as_deref().map(|t| parse_per(t, &a.profile_rule)).transpose()?;
    let per_param: FlightParam = a.per_param.parse().context("--per-param")?;
    if per.is_some() {
        if !matches!(per_param, FlightParam::Vg | FlightParam::Mg) {
            bail!("--per-param {per_param}: only vg or mg can be fitted per segment");
        }
        if fit.contains(&per_param) {
            bail!("--per-param {per_param} is fitted per segment: remove it from --fit");
        }
        if a.toml_out.is_some() {
            bail!(
                "--toml-out writes one calibration; with --per the segment estimates are in --json (fit without --per for the file)"
            );
        }
    } else if a.segment_figure.is_some() {
        bail!("--segment-figure needs --per");
    } else if a.segments_out.is_some() {
        bail!("--segments-out needs --per");
    }
    let mut initial = FlightParams::default();
    if let Some(s) = &a.set {
        assignments("--set", s, &fit, &mut initial)?;
    }
    if let Some(s) = &a.initial {
        assignments("--initial", s, &fit, &mut initial)?;
    }
    let config = FitConfig {
        fit,
        initial,
        min_depth: a.min_depth,
        max_depth: a.max_depth,
        rho0: a.rho0,
        adcp_weight: a.adcp_weight,
        max_iterations: 200,
    };
    let formats = (figure_format, segment_format);
    let model = a.model.model()?;
    fit_and_write(&model, &a, config, per, per_param, outputs, formats, (k_m0, k_m))
}

/// The fit of `model` and everything it writes.
#[allow(clippy::too_many_arguments)]
fn fit_and_write(
    model: &SlocumFlight,
    a: &Args,
    config: FitConfig,
    per: Option<Split>,
    per_param: FlightParam,
    mut outputs: Outputs,
    (figure_format, segment_format): (Option<Format>, Option<Format>),
    (k_m0, k_m): (f64, f64),
) -> Result<()> {
    let (log, report, name) = source_log(a)?;
    let mut profiles_found = None;
    let result = match &per {
        None => calibrate_with(model, &log, &config, &NalgebraSvd::new()),
        Some(per) => {
            let (segments, found) = per.segments(&log);
            if let (Some((dives, climbs)), Split::Profile(rule)) = (found, per) {
                profiles_found = Some((dives, climbs, *rule));
            }
            calibrate_segments_with(model, &log, &config, per_param, &segments, &NalgebraSvd::new())
        }
    }
    .with_context(|| name.clone())?;
    let k = KForm::from_params(&result.params, a.rho0);
    let (sets, set_of) = result.sets(log.len());
    let trace = FlightTrace::flown(model, &log, (&sets, &set_of), a.rho0, (a.min_depth, a.max_depth))
        .with_context(|| name.clone())?;
    if a.toml_out.is_some() {
        let origin = std::env::args().skip(1).collect::<Vec<_>>().join(" ").replace(['\n', '\r'], " ");
        let calibration = Calibration {
            params: result.params,
            rho0: a.rho0,
            min_depth: a.min_depth,
            max_depth: a.max_depth,
            model: *model,
        };
        let text =
            format!("{}\n{}", k.to_toml_section(k_m0, k_m, &format!("glider {origin}")), calibration.to_toml_section());
        outputs.put("--toml-out", text.into_bytes());
    }
    if a.out.is_some() {
        outputs.put("--out", trace.to_csv().into_bytes());
    }
    let what = match model {
        SlocumFlight::Steady => "Flight-model calibration",
        SlocumFlight::Dynamic(_) => "Dynamic flight-model calibration",
    };
    let title = format!(
        "{what} of {}",
        a.data.as_ref().and_then(|d| d.file_name()).map_or(name.clone(), |f| f.to_string_lossy().into())
    );
    let adcp = log.u_adcp_m_s.as_deref();
    if let Some(f) = figure_format {
        outputs.put("--figure", flight_figure(f, &trace, adcp, &title)?);
    }
    if a.svg.is_some() {
        outputs.put("--svg", flight_figure(Format::Svg, &trace, adcp, &title)?);
    }
    if let (Some(f), Some((q, est))) = (segment_format, &result.per_segment) {
        let what = if *q == FlightParam::Vg { "V_g" } else { "m_g" };
        let t = format!("{what} per segment with +-1 standard error, {}", title.to_lowercase());
        outputs.put("--segment-figure", segment_figure(f, *q, est, &t)?);
    }
    if let (Some(_), Some(table)) = (&a.segments_out, result.segments_csv()) {
        outputs.put("--segments-out", table.into_bytes());
    }
    outputs.commit()?;
    if a.json {
        return print_json(&fit_json(&result, &k, &report, profiles_found)?);
    }
    print_table(&name, a, &result, &k, &report)
}

fn fit_json(
    result: &FlightFit,
    k: &KForm,
    report: &LogReport,
    profiles: Option<(usize, usize, ProfileRule)>,
) -> Result<Value> {
    let mut v = serde_json::to_value(FlightReport::new(result, k))?;
    v["log"] = report_json(report);
    if let Some((dives, climbs, rule)) = profiles {
        v["profiles"] = json!({
            "dives": dives, "climbs": climbs,
            "rule": { "hysteresis_m": rule.hysteresis_m, "min_range_m": rule.min_range_m, "min_duration_s": rule.min_duration_s },
        });
    }
    Ok(v)
}

fn print_table(name: &str, a: &Args, result: &FlightFit, k: &KForm, report: &LogReport) -> Result<()> {
    outln!("flight-fit of {name} ({} samples in {}..{} m)", result.samples_used, a.min_depth, a.max_depth)?;
    for line in report.notes() {
        outln!("  log: {line}")?;
    }
    for ((q, v), s) in result.names.iter().zip(&result.values).zip(&result.std_error) {
        outln!("  {:<10} {v:>14.6} +- {s:.3e}", q.name())?;
    }
    if let Some((q, est)) = &result.per_segment {
        outln!("  {q} per segment:")?;
        for e in est {
            outln!(
                "    {:<10} {:>14.8} +- {:.3e}  ({} samples, rms {:.4} m/s)",
                e.label,
                e.value,
                e.std_error,
                e.samples,
                e.rms_vertical_speed
            )?;
        }
    }
    outln!("  rms w misfit {:.6} m/s", result.rms_vertical_speed)?;
    if let Some(c) = result.adcp {
        outln!("  U - U_adcp   rms {:.6} m/s, bias {:+.6} m/s ({} samples)", c.rms, c.bias, c.samples)?;
    }
    outln!("  K form at rho0 = {}: k_l = {:.4}, k_d0 = {:.4}, k_d = {:.4}", a.rho0, k.k_l, k.k_d0, k.k_d)?;
    for n in result.identifiability_notes() {
        outln!("  note: {n}")?;
    }
    Ok(())
}
