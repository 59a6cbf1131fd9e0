//! `glider fisher`: the Fisher information of an input schedule, its Cramer-Rao bounds and the
//! A/D/E design criteria, from exact output sensitivities.
use crate::common::{InitialGlide, ParamsArg, parse_list, print_json};
use crate::observe::{InitialArg, ObserveArgs, parse_parameters};
use anyhow::{Context, Result, bail};
use ballast_actuator::Schedule;
use glider_model::integrate::Dop853;
use sensitivity::{Criteria, Experiment, ExperimentSpec, FisherReport, InitialCondition};
use std::path::PathBuf;

/// Flags of `glider fisher`.
#[derive(Debug, clap::Args)]
#[command(
    allow_negative_numbers = true,
    after_help = "Example:\n  glider fisher --params params/report-glider.toml --schedule examples/pulses.csv --duration 250 --json\n\n\
The outputs (default Omega2, v1, v3; any of --outputs) are sampled at t = dt, 2 dt, ..., T with\n\
white Gaussian noise of the given standard deviations. The A-optimal cost is\n\
sum_i (F^-1)_ii / max(|p_i|, 1)^2 over the parameters and the initial-state unknowns (depth0,\n\
omega2_0, ...: scale 1 in their units). From a real experiment's sensors:\n  \
glider fisher --schedule examples/pulses.csv --duration 250 --outputs theta,depth,speed \\\n    \
--noise 2e-3,0.02,0.01 --initial-state trim --json"
)]
pub struct Args {
    #[command(flatten)]
    params: ParamsArg,
    /// Input schedule (CSV: t_start_s,fore_cmd_kg,aft_cmd_kg,max_rate_kg_per_s).
    #[arg(long, value_name = "S.csv")]
    schedule: PathBuf,
    /// Duration of the experiment (s).
    #[arg(long, value_name = "T")]
    duration: f64,
    /// Interval between samples (s).
    #[arg(long, value_name = "DT", default_value_t = 1.0)]
    sample_interval: f64,
    /// Noise standard deviations, one per output of --outputs, in its units (default for
    /// omega2,v1,v3: 1e-3,5e-3,5e-3 in rad/s, m/s, m/s; required for other outputs).
    #[arg(long, value_name = "S1,S2,...", allow_hyphen_values = true)]
    noise: Option<String>,
    #[command(flatten)]
    observe: ObserveArgs,
    /// How the state at t = 0 is defined: known (the steady glide of --glide-angle-deg/--speed
    /// or of --initial-fills, independent of the parameters), trim (the steady glide of
    /// --initial-fills for the current parameters or, without --initial-fills, the steady
    /// glide of --glide-angle-deg/--speed, whose fills then follow the parameters) or
    /// estimate (Omega2, v1, v3, theta at t = 0 unknown).
    #[arg(long, value_enum, default_value_t = InitialArg::Known)]
    initial_state: InitialArg,
    /// Initial fore and aft fills (kg): the glider starts in their steady glide (instead of the
    /// one of --glide-angle-deg/--speed).
    #[arg(long, value_name = "F,A", allow_hyphen_values = true)]
    initial_fills: Option<String>,
    /// Parameters to compute the information for (comma separated; any of k_l0, k_l, k_d0,
    /// k_d, k_m0, k_m, k_omega2, pitch_inertia, added_mass_axial, added_mass_normal,
    /// movable_mass, movable_mass_z, displaced_mass, hull_mass).
    #[arg(long, alias = "estimate", value_name = "LIST", default_value = "k_l0,k_l,k_d0,k_d,k_m0,k_m")]
    parameters: String,
    #[command(flatten)]
    initial: InitialGlide,
    /// Relative tolerance of the integration (states and sensitivities).
    #[arg(long, default_value = "1e-8")]
    rtol: f64,
    /// Absolute tolerance of the integration.
    #[arg(long, default_value = "1e-9")]
    atol: f64,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    json: bool,
}

/// Runs the command.
pub fn run(a: Args) -> Result<()> {
    let file = a.params.load()?;
    let engines = file.require_engines()?;
    let sched = Schedule::from_csv_path(&a.schedule, engines.capacity)?;
    let sensors = a.observe.sensors(a.noise.as_deref())?;
    let params = parse_parameters("--parameters", &a.parameters)?;
    let (y0, fills0) = initial(&a, &file, &engines)?;
    let spec = ExperimentSpec {
        sensors,
        parameters: params,
        sample_interval: Some(a.sample_interval),
        initial_depth: a.observe.initial_depth,
        initial: match (a.initial_state, &a.initial_fills) {
            (InitialArg::Known, _) => InitialCondition::Known { y0, fills: fills0 },
            (InitialArg::Trim, Some(_)) => InitialCondition::TrimAtFills { fills: fills0 },
            (InitialArg::Trim, None) => {
                InitialCondition::TrimAtGlide { xi: a.initial.glide_angle_deg.to_radians(), speed: a.initial.speed }
            }
            (InitialArg::Estimate, _) => InitialCondition::Estimate { y0, fills: fills0 },
        },
    };
    let exp = Experiment::from_file(&file)?.with_spec(&spec)?.with_integrator(Dop853::new(a.rtol, a.atol)?);
    if !(a.duration.is_finite() && a.duration > 0.0) {
        bail!("--duration {}: must be a positive time in s", ballast_actuator::show_number(a.duration));
    }
    let report = FisherReport::compute(&exp, &sched, &y0, fills0, a.duration)?;
    let c = &report.criteria;
    crate::common::ensure_finite(
        "fisher",
        report.parameters.iter().zip(&report.crb_sd).map(|(n, v)| (format!("the CRB sd of {n}"), *v)).chain([
            ("the A-optimal cost".to_string(), c.a_optimal),
            ("the D-optimal cost".to_string(), c.d_optimal),
            ("the E-optimal cost".to_string(), c.e_optimal),
        ]),
    )?;
    if a.json {
        return print_json(&serde_json::to_value(&report)?);
    }
    let FisherReport { parameters: names, nominal, crb_sd: crb, criteria, samples, .. } = &report;
    let Criteria { a_optimal: ca, d_optimal: cd, e_optimal: ce } = criteria;
    outln!("Fisher information of {} over {} s ({samples} samples)", a.schedule.display(), a.duration)?;
    outln!("  {:<18} {:>14} {:>14} {:>12}", "parameter", "nominal", "CRB sd", "CRB sd / scale")?;
    for (i, n) in names.iter().enumerate() {
        let p = nominal[i];
        outln!("  {n:<18} {p:>14.6} {:>14.6e} {:>12.4e}", crb[i], crb[i] / p.abs().max(1.0))?;
    }
    outln!("  (scale = max(|nominal|, 1): the CRB relative to the coefficient, or absolute where it is below 1)")?;
    outln!("  A-optimal cost {ca:.6e}   D-optimal {cd:.6}   E-optimal {ce:.6e}")?;
    Ok(())
}

/// The state and fills at t = 0: the steady glide of --initial-fills (at the vehicle file's
/// coefficients) or of --glide-angle-deg/--speed, at the depth of --initial-depth (or 0).
pub fn initial(
    a: &Args,
    file: &glider_model::VehicleFile,
    engines: &ballast_actuator::TwinEngines,
) -> Result<(nalgebra::SVector<f64, 6>, (f64, f64))> {
    let (mut y0, fills0) = match &a.initial_fills {
        Some(text) => {
            let v = parse_list("--initial-fills", text)?;
            let [f, af] = v[..] else { bail!("--initial-fills: expected two values F,A [kg]") };
            engines.check_fill("fore", f).context("--initial-fills")?;
            engines.check_fill("aft", af).context("--initial-fills")?;
            let glider =
                glider_model::TwinEngineGlider { vehicle: file.vehicle, engines: *engines, hydro: file.hydrodynamics };
            let trim = glider_model::trim::trim_at_fills(&glider, (f, af), &[]).context("--initial-fills")?;
            (trim.state, (f, af))
        }
        None => {
            let (glide, fills0) = a.initial.solve(file)?;
            (glide.twin_state(), fills0.expect("engines present"))
        }
    };
    y0[1] = a.observe.depth()?.unwrap_or(0.0);
    Ok((y0, fills0))
}
