//! `glider identify`: the six hydrodynamic coefficients from measured (Omega2, v1, v3), by the
//! report's equation error or by output error (maximum likelihood), with conventional and
//! colored-residual corrected standard errors (the `lsq-ident` README, "Identification").
use crate::cmd::fisher::parse_list;
use crate::common::{InitialGlide, ParamsArg, print_json};
use anyhow::{Context, Result, bail};
use ballast_actuator::Schedule;
use lsq_ident::{
    EquationError, FaerSvd, IdentProblem, Identification, LagWindow, LeastSquares, Measurements, NalgebraSvd,
    NoiseWeighting, OutputError, SavitzkyGolay, ThetaSource,
};
use nalgebra::SVector;
use sensitivity::NoiseModel;
use serde_json::json;
use std::path::PathBuf;

/// The identification method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum MethodArg {
    /// The report's method (eqs. 13-14): smoothed derivatives, inverse dynamics, linear least
    /// squares. Biased by the noise in the derivatives and regressors.
    EquationError,
    /// Maximum likelihood: Gauss-Newton / Levenberg-Marquardt on the simulated outputs with
    /// exact sensitivities.
    OutputError,
}

/// Where output error starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum StartArg {
    /// The [hydrodynamics] values of the vehicle file.
    Params,
    /// The equation-error estimate from the same data.
    EquationError,
}

/// Where equation error takes theta from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ThetaArg {
    /// The data's `theta` column if it has one, else the integrated Omega2.
    Auto,
    /// Trapezoid integral of the measured Omega2 from the initial theta.
    Integrated,
    /// The data's `theta` column.
    Measured,
}

/// The least-squares backend.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum SolverArg {
    /// faer thin SVD.
    Faer,
    /// nalgebra SVD (rank) and Householder QR (solution).
    Nalgebra,
}

/// Flags of `glider identify`.
#[derive(Debug, clap::Args)]
#[command(
    allow_negative_numbers = true,
    after_help = "Example:\n  glider simulate --params params/report-glider.toml --schedule examples/pulses.csv --duration 250 --out meas.csv\n  \
glider identify --params params/report-glider.toml --schedule examples/pulses.csv --data meas.csv --method output-error --json\n\n\
meas.csv: header with t,omega2,v1,v3 (any order, extra columns allowed), SI units, times increasing;\n\
samples at t > 0 are fitted. The initial state and fills at t = 0 are known inputs, taken from:\n  \
1. a row at t = 0 with theta, fore_fill, aft_fill columns (as `glider simulate` writes);\n  \
2. else --initial-theta-deg and --initial-fills;\n  \
3. else the steady glide of --glide-angle-deg/--speed computed with the vehicle file's\n     \
coefficients: only an approximation when those coefficients are merely a guess.\n\
Omega2, v1, v3 at t = 0 come from the t = 0 row when there is one, else from that steady glide."
)]
pub struct Args {
    #[command(flatten)]
    params: ParamsArg,
    /// Input schedule (CSV: t_start_s,fore_cmd_kg,aft_cmd_kg,max_rate_kg_per_s).
    #[arg(long, value_name = "S.csv")]
    schedule: PathBuf,
    /// Measurements (CSV with at least t,omega2,v1,v3).
    #[arg(long, value_name = "meas.csv")]
    data: PathBuf,
    /// Identification method.
    #[arg(long, value_enum)]
    method: MethodArg,
    /// Duration of the experiment [s] (default: the last sample time); samples after it are
    /// errors.
    #[arg(long, value_name = "T")]
    duration: Option<f64>,
    /// Initial pitch [deg], when the data have no t = 0 row with a theta column.
    #[arg(long, value_name = "DEG", allow_hyphen_values = true)]
    initial_theta_deg: Option<f64>,
    /// Initial fore and aft fills [kg], when the data have no t = 0 row with fill columns.
    #[arg(long, value_name = "F,A", allow_hyphen_values = true)]
    initial_fills: Option<String>,
    #[command(flatten)]
    initial: InitialGlide,
    /// Output error: start from the vehicle file's coefficients or the equation-error estimate.
    #[arg(long, value_enum, default_value_t = StartArg::Params)]
    start: StartArg,
    /// Output error: fixed noise standard deviations of Omega2 [rad/s], v1, v3 [m/s] for the
    /// weights (default: estimated from the residuals, maximum likelihood).
    #[arg(long, value_name = "S1,S2,S3", allow_hyphen_values = true)]
    noise: Option<String>,
    /// Output error: relative tolerance of the integration of outputs and sensitivities.
    #[arg(long, default_value_t = 1e-10)]
    rtol: f64,
    /// Output error: absolute tolerance of the integration.
    #[arg(long, default_value_t = 1e-12)]
    atol: f64,
    /// Output error: the most Gauss-Newton iterations (1 to 10000).
    #[arg(long, default_value_t = 50, value_parser = counted(1, 10_000))]
    max_iterations: usize,
    /// Equation error: half width h of the Savitzky-Golay window (2h + 1 samples; 1 to 1000).
    #[arg(long, default_value_t = 5, value_parser = counted(1, SavitzkyGolay::MAX_HALF_WIDTH as u64))]
    sg_half_width: usize,
    /// Equation error: degree of the Savitzky-Golay polynomial (1 to 6).
    #[arg(long, default_value_t = 3, value_parser = counted(1, 6))]
    sg_degree: usize,
    /// Equation error: where theta comes from.
    #[arg(long, value_enum, default_value_t = ThetaArg::Auto)]
    theta: ThetaArg,
    /// Lags summed by the colored-residual correction (default ceil(sqrt(N)); 0 to 10000000,
    /// clipped to N - 1).
    #[arg(long, value_name = "L", value_parser = counted(0, sensitivity::MAX_SAMPLES as u64))]
    lags: Option<usize>,
    /// Least-squares backend.
    #[arg(long, value_enum, default_value_t = SolverArg::Faer)]
    solver: SolverArg,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    json: bool,
}

/// A parser of an integer flag in `lo..=hi` (clap names the flag, the value and the range).
fn counted(lo: u64, hi: u64) -> clap::builder::RangedU64ValueParser<usize> {
    clap::builder::RangedU64ValueParser::<usize>::new().range(lo..=hi)
}

/// Runs the command.
pub fn run(a: Args) -> Result<()> {
    match a.solver {
        SolverArg::Faer => run_with(&a, &FaerSvd::new()),
        SolverArg::Nalgebra => run_with(&a, &NalgebraSvd::new()),
    }
}

fn run_with<S: LeastSquares>(a: &Args, solver: &S) -> Result<()> {
    let file = a.params.load()?;
    let engines = file.require_engines()?;
    let schedule = Schedule::from_csv_path(&a.schedule, engines.capacity)?;
    let data = Measurements::from_csv_path(&a.data)?;
    let last = data.last_time();
    let t_end = match a.duration {
        Some(t) if !(t.is_finite() && t > 0.0) => {
            bail!("--duration {}: must be a positive time in s", ballast_actuator::show_number(t))
        }
        Some(t) if t > last * (1.0 + 1e-12) => bail!(
            "--duration {t} s runs past the data ({} ends at t = {last} s): what the input does after {last} s \
             would not be identified from; give --duration {last} or data that cover the run",
            a.data.display()
        ),
        Some(t) => t,
        None => last,
    };
    if a.theta == ThetaArg::Measured && data.theta.is_none() {
        bail!("--theta measured: {} has no theta column", a.data.display());
    }
    let (y0, fills0, source) = initial_state(a, &file, &data)?;
    if a.initial_fills.is_some() {
        engines.check_fill("fore", fills0.0).context("--initial-fills")?;
        engines.check_fill("aft", fills0.1).context("--initial-fills")?;
    }
    let problem = IdentProblem::new(file.vehicle, file.hydrodynamics, engines, schedule, y0, fills0, t_end)
        .context("identification problem")?;
    // Samples after the end are named as such before the fills are compared (a shorter
    // --duration would otherwise read as data from another input).
    data.check_span(t_end).with_context(|| format!("--duration {t_end}"))?;
    // Data written by `glider simulate` carry the fills: they must be the schedule's.
    let fills = problem.fills()?;
    data.check_fills(|t| fills.fills(t), 1e-6, &format!("--schedule {}", a.schedule.display()))?;
    let lags = a.lags.map_or(LagWindow::Auto, LagWindow::Lags);
    let ee = EquationError {
        differentiator: SavitzkyGolay::new(a.sg_half_width, a.sg_degree)?,
        theta: match a.theta {
            ThetaArg::Auto => ThetaSource::Auto,
            ThetaArg::Integrated => ThetaSource::Integrated,
            ThetaArg::Measured => ThetaSource::Measured,
        },
        lags,
    };
    let id = match a.method {
        MethodArg::EquationError => ee.identify(&problem, &data, solver)?,
        MethodArg::OutputError => {
            let noise = match &a.noise {
                None => NoiseWeighting::Estimated,
                Some(text) => {
                    let v = parse_list("--noise", text)?;
                    let [s1, s2, s3] = v[..] else { bail!("--noise: expected three values (Omega2, v1, v3)") };
                    NoiseWeighting::Fixed(NoiseModel::new([s1, s2, s3])?)
                }
            };
            let oe = OutputError {
                rtol: a.rtol,
                atol: a.atol,
                max_iterations: a.max_iterations,
                noise,
                lags,
                ..OutputError::default()
            };
            let start = match a.start {
                StartArg::Params => problem.clone(),
                StartArg::EquationError => {
                    let e = ee.identify(&problem, &data, solver).context("equation-error start")?;
                    problem.with_hydro(e.hydro(&problem.hydro))
                }
            };
            oe.identify(&start, &data, solver)?
        }
    };
    if !id.converged {
        eprintln!("warning: output error did not converge in {} iterations", id.iterations);
    }
    for (name, k) in id.names.iter().zip(&id.estimate) {
        if (name == "k_d0" || name == "k_d") && *k < 0.0 {
            eprintln!(
                "warning: {name} = {k:.6} < 0 is a negative drag: check that the data, the schedule and the vehicle \
                 file belong together"
            );
        }
    }
    report(a, &id, &problem, source)
}

/// The initial state, fills and a word on where they came from (see the command's help).
fn initial_state(
    a: &Args,
    file: &glider_model::VehicleFile,
    data: &Measurements,
) -> Result<(SVector<f64, 6>, (f64, f64), &'static str)> {
    let row = data.initial;
    let flag_fills = match &a.initial_fills {
        Some(text) => {
            let v = parse_list("--initial-fills", text)?;
            let [f, af] = v[..] else { bail!("--initial-fills: expected two values F,A [kg]") };
            Some((f, af))
        }
        None => None,
    };
    let row_theta = row.and_then(|r| r.theta);
    let row_fills = row.and_then(|r| r.fills);
    // What the t = 0 row gives, the flags may not contradict.
    if row_theta.is_some() && a.initial_theta_deg.is_some() {
        bail!("--initial-theta-deg: {} has a t = 0 row with theta, which gives the initial pitch", a.data.display());
    }
    if row_fills.is_some() && flag_fills.is_some() {
        bail!("--initial-fills: {} has a t = 0 row with the fills, which give the initial fills", a.data.display());
    }
    let theta = row_theta.or(a.initial_theta_deg.map(f64::to_radians));
    let fills = row_fills.or(flag_fills);
    let need_glide = theta.is_none() || fills.is_none() || row.is_none();
    let glide = if need_glide { Some(a.initial.solve(file)?) } else { None };
    let theta = theta.unwrap_or_else(|| glide.as_ref().expect("solved").0.theta);
    let fills = match fills {
        Some(f) => f,
        None => glide.as_ref().and_then(|g| g.1).context("initial fills")?,
    };
    let outputs = match row {
        Some(r) => r.y,
        None => {
            let g = &glide.as_ref().expect("solved").0;
            [0.0, g.v1, g.v3]
        }
    };
    let source =
        match (row_theta.is_some() && row_fills.is_some(), a.initial_theta_deg.is_some() || flag_fills.is_some()) {
            (true, _) => "data row at t = 0",
            (false, true) => "flags (steady glide for what they leave out)",
            (false, false) => "steady glide of --glide-angle-deg/--speed with the vehicle file's coefficients",
        };
    Ok((SVector::<f64, 6>::from([0.0, 0.0, theta, outputs[0], outputs[1], outputs[2]]), fills, source))
}

fn report(a: &Args, id: &Identification, p: &IdentProblem, source: &str) -> Result<()> {
    let named = |what: &'static str, v: &[f64]| -> Vec<(String, f64)> {
        id.names.iter().zip(v).map(|(n, x)| (format!("{what} of {n}"), *x)).collect()
    };
    crate::common::ensure_finite(
        id.method,
        named("the estimate", &id.estimate)
            .into_iter()
            .chain(named("the standard error", &id.std_error))
            .chain(named("the corrected standard error", &id.std_error_corrected))
            .chain(id.residual_names.iter().zip(id.residual_rms).map(|(n, r)| (format!("the {n} residual rms"), r)))
            .chain([("the cost".to_string(), id.cost)]),
    )?;
    if a.json {
        return print_json(&json!({
            "method": id.method,
            "parameters": id.names,
            "estimate": id.estimate,
            "std_error": id.std_error,
            "std_error_corrected": id.std_error_corrected,
            "residual_names": id.residual_names,
            "residual_rms": id.residual_rms,
            "noise_sd": id.noise_sd,
            "samples": id.samples,
            "iterations": id.iterations,
            "converged": id.converged,
            "cost": id.cost,
            "lags": id.lags,
            "duration": p.t_end,
            "initial": {
                "source": source,
                "theta": p.y0[2],
                "omega2": p.y0[3],
                "v1": p.y0[4],
                "v3": p.y0[5],
                "fore_fill": p.fills0.0,
                "aft_fill": p.fills0.1,
            },
        }));
    }
    outln!(
        "{} identification from {} ({} samples, {} s; initial state: {source})",
        id.method,
        a.data.display(),
        id.samples,
        p.t_end
    )?;
    outln!("  {:<8} {:>14} {:>14} {:>14}", "param", "estimate", "std error", "corrected")?;
    for i in 0..id.names.len() {
        outln!(
            "  {:<8} {:>14.6} {:>14.6e} {:>14.6e}",
            id.names[i],
            id.estimate[i],
            id.std_error[i],
            id.std_error_corrected[i]
        )?;
    }
    let rms: Vec<String> = id.residual_names.iter().zip(id.residual_rms).map(|(n, r)| format!("{n} {r:.4e}")).collect();
    outln!("  residual rms: {}", rms.join(", "))?;
    outln!("  iterations {}, converged {}, correction lags {}", id.iterations, id.converged, id.lags)?;
    Ok(())
}
