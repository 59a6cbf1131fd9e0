//! `glider fisher`: the Fisher information of an input schedule, its Cramer-Rao bounds and the
//! A/D/E design criteria, from exact output sensitivities.
use crate::common::{InitialGlide, ParamsArg, print_json};
use anyhow::{Context, Result, bail};
use ballast_actuator::Schedule;
use glider_model::Parameter;
use glider_model::integrate::Dop853;
use sensitivity::{Criteria, Experiment, FisherReport, NoiseModel};
use std::path::PathBuf;

/// Flags of `glider fisher`.
#[derive(Debug, clap::Args)]
#[command(
    allow_negative_numbers = true,
    after_help = "Example:\n  glider fisher --params params/report-glider.toml --schedule examples/pulses.csv --duration 250 --json\n\n\
The outputs (Omega2, v1, v3) are sampled at t = dt, 2 dt, ..., T with white Gaussian noise of\n\
the given standard deviations. The A-optimal cost is sum_i (F^-1)_ii / max(|p_i|, 1)^2."
)]
pub struct Args {
    #[command(flatten)]
    params: ParamsArg,
    /// Input schedule (CSV: t_start_s,fore_cmd_kg,aft_cmd_kg,max_rate_kg_per_s).
    #[arg(long, value_name = "S.csv")]
    schedule: PathBuf,
    /// Duration of the experiment [s].
    #[arg(long, value_name = "T")]
    duration: f64,
    /// Interval between samples [s].
    #[arg(long, value_name = "DT", default_value_t = 1.0)]
    sample_interval: f64,
    /// Noise standard deviations of Omega2 [rad/s], v1 and v3 [m/s].
    #[arg(long, value_name = "S1,S2,S3", default_value = "1e-3,5e-3,5e-3", allow_hyphen_values = true)]
    noise: String,
    /// Parameters to compute the information for (comma separated; any of k_l0, k_l, k_d0,
    /// k_d, k_m0, k_m, k_omega2, pitch_inertia, added_mass_axial, added_mass_normal,
    /// movable_mass, movable_mass_z, displaced_mass, hull_mass).
    #[arg(long, value_name = "LIST", default_value = "k_l0,k_l,k_d0,k_d,k_m0,k_m")]
    parameters: String,
    #[command(flatten)]
    initial: InitialGlide,
    /// Relative tolerance of the integration (states and sensitivities).
    #[arg(long, default_value_t = 1e-8)]
    rtol: f64,
    /// Absolute tolerance of the integration.
    #[arg(long, default_value_t = 1e-9)]
    atol: f64,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    json: bool,
}

/// Parses a comma-separated list of numbers.
pub fn parse_list(flag: &str, text: &str) -> Result<Vec<f64>> {
    text.split(',').map(|s| s.trim().parse::<f64>().with_context(|| format!("{flag}: `{s}` is not a number"))).collect()
}

/// Runs the command.
pub fn run(a: Args) -> Result<()> {
    let file = a.params.load()?;
    let engines = file.require_engines()?;
    let (glide, fills0) = a.initial.solve(&file)?;
    let fills0 = fills0.expect("engines present");
    let sched = Schedule::from_csv_path(&a.schedule, engines.capacity)?;
    let noise = parse_list("--noise", &a.noise)?;
    let [s1, s2, s3] = noise[..] else { bail!("--noise: expected three values (Omega2, v1, v3), got {}", noise.len()) };
    let params: Vec<Parameter> =
        a.parameters.split(',').map(|s| s.parse::<Parameter>().context("--parameters")).collect::<Result<_>>()?;
    let exp = Experiment::from_file(&file)?
        .with_parameters(&params)?
        .with_noise(NoiseModel::new([s1, s2, s3])?)
        .with_sample_interval(a.sample_interval)?
        .with_integrator(Dop853::new(a.rtol, a.atol)?);
    if !(a.duration.is_finite() && a.duration > 0.0) {
        bail!("--duration {}: must be a positive time in s", a.duration);
    }
    let report = FisherReport::compute(&exp, &sched, &glide.twin_state(), fills0, a.duration)?;
    if a.json {
        return print_json(&serde_json::to_value(&report)?);
    }
    let FisherReport { parameters: names, nominal, crb_sd: crb, criteria, samples, .. } = &report;
    let Criteria { a_optimal: ca, d_optimal: cd, e_optimal: ce } = criteria;
    outln!("Fisher information of {} over {} s ({samples} samples)", a.schedule.display(), a.duration)?;
    outln!("  {:<18} {:>14} {:>14} {:>12}", "parameter", "nominal", "CRB sd", "CRB sd / s_i")?;
    for (i, n) in names.iter().enumerate() {
        let p = nominal[i];
        outln!("  {n:<18} {p:>14.6} {:>14.6e} {:>12.4e}", crb[i], crb[i] / p.abs().max(1.0))?;
    }
    outln!("  A-optimal cost {ca:.6e}   D-optimal {cd:.6}   E-optimal {ce:.6e}")?;
    Ok(())
}
