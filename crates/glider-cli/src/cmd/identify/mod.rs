//! `glider identify`: hydrodynamic coefficients from measured outputs, by the report's
//! equation error (from Omega2, v1, v3) or by output error (maximum likelihood, any sensor
//! set, one or several experiments), with conventional and colored-residual corrected standard
//! errors (the `lsq-ident` README, "Identification").
use crate::cmd::fisher::parse_list;
use crate::cmd::identify_oe;
use crate::common::{InitialGlide, Outputs, ParamsArg, print_json};
use crate::observe::{InitialArg, ObserveArgs, parse_parameters};
use anyhow::{Context, Result, bail};
use ballast_actuator::Schedule;
use lsq_ident::{
    EquationError, FaerSvd, IdentProblem, Identification, LagWindow, LeastSquares, Measurements, NalgebraSvd,
    SavitzkyGolay, ThetaSource,
};
use nalgebra::SVector;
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
    /// The (hydrodynamics) values of the vehicle file.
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
From a real experiment (pitch, depth and speed logged from t = 1 s, fills known):\n  \
glider identify --schedule S.csv --data log.csv --method output-error --outputs theta,depth,speed \\\n    \
--noise 2e-3,0.02,0.01 --initial-state trim --initial-fills 0.760028,0.310761 --out-params fit.toml\n\n\
meas.csv: header with t and one column per output of --outputs (default omega2,v1,v3; any order,\n\
extra columns allowed), SI units, times increasing; samples at t > 0 are fitted. Repeat\n\
--schedule S --data D to fit several experiments jointly (output error).\n\
--initial-state (default: known when every data file has a full t = 0 row with theta, omega2,\n\
v1, v3, fore_fill, aft_fill, as `glider simulate` writes; else trim when the fills are known;\n\
else known from the steady glide of --glide-angle-deg/--speed, with a warning):\n  \
known: the t = 0 row, else --initial-theta-deg/--initial-fills, else the steady glide of\n         \
--glide-angle-deg/--speed with the vehicle file's coefficients (a warning says so: biased\n         \
when those coefficients are a guess);\n  \
trim: the steady glide of the known fills (t = 0 row or --initial-fills) for the current\n        \
coefficients, recomputed at every iterate;\n  \
estimate: Omega2, v1, v3, theta at t = 0 estimated (omega2_0, v1_0, v3_0, theta_0).\n\
With depth an output, depth0 (the depth at t = 0) is estimated unless --initial-depth gives it."
)]
pub struct Args {
    #[command(flatten)]
    pub(crate) params: ParamsArg,
    /// Input schedule (CSV: t_start_s,fore_cmd_kg,aft_cmd_kg,max_rate_kg_per_s); repeat with
    /// --data for several experiments, paired in order.
    #[arg(long, value_name = "S.csv", required = true)]
    pub(crate) schedule: Vec<PathBuf>,
    /// Measurements (CSV with t and one column per output); repeat with --schedule.
    #[arg(long, value_name = "meas.csv", required = true)]
    pub(crate) data: Vec<PathBuf>,
    #[command(flatten)]
    pub(crate) observe: ObserveArgs,
    /// Output error: how the state at t = 0 is defined (see below; default known with a full
    /// t = 0 row, else trim when the initial fills are known).
    #[arg(long, value_enum)]
    pub(crate) initial_state: Option<InitialArg>,
    /// Output error: the parameters to estimate, comma separated (the others keep the vehicle
    /// file's values); default the six K's.
    #[arg(long, value_name = "LIST", default_value = "k_l0,k_l,k_d0,k_d,k_m0,k_m")]
    pub(crate) estimate: String,
    /// Write the vehicle file with the estimates in place (TOML), for design, simulation or
    /// a redesign at the estimate.
    #[arg(long, value_name = "fit.toml")]
    pub(crate) out_params: Option<PathBuf>,
    /// Identification method.
    #[arg(long, value_enum)]
    pub(crate) method: MethodArg,
    /// Duration of the experiment (s) (default: the last sample time); samples after it are
    /// errors.
    #[arg(long, value_name = "T")]
    pub(crate) duration: Option<f64>,
    /// Initial pitch (deg), when the data have no t = 0 row with a theta column.
    #[arg(long, value_name = "DEG", allow_hyphen_values = true)]
    pub(crate) initial_theta_deg: Option<f64>,
    /// Initial fore and aft fills (kg), when the data have no t = 0 row with fill columns.
    #[arg(long, value_name = "F,A", allow_hyphen_values = true)]
    pub(crate) initial_fills: Option<String>,
    #[command(flatten)]
    pub(crate) initial: InitialGlide,
    /// Output error: start from the vehicle file's coefficients or the equation-error estimate.
    #[arg(long, value_enum, default_value_t = StartArg::Params)]
    pub(crate) start: StartArg,
    /// Output error: fixed noise standard deviations, one per output of --outputs in its units,
    /// for the weights (default: estimated from the residuals, maximum likelihood).
    #[arg(long, value_name = "S1,S2,...", allow_hyphen_values = true)]
    pub(crate) noise: Option<String>,
    /// Output error: relative tolerance of the integration of outputs and sensitivities.
    #[arg(long, default_value = "1e-10")]
    pub(crate) rtol: f64,
    /// Output error: absolute tolerance of the integration.
    #[arg(long, default_value = "1e-12")]
    pub(crate) atol: f64,
    /// Output error: the most Gauss-Newton iterations (1 to 10000).
    #[arg(long, value_name = "N", default_value_t = 50, value_parser = counted(1, 10_000))]
    pub(crate) max_iterations: usize,
    /// Equation error: half width h of the Savitzky-Golay window (2h + 1 samples; 1 to 1000).
    #[arg(long, value_name = "H", default_value_t = 5, value_parser = counted(1, SavitzkyGolay::MAX_HALF_WIDTH as u64))]
    pub(crate) sg_half_width: usize,
    /// Equation error: degree of the Savitzky-Golay polynomial (1 to 6).
    #[arg(long, value_name = "D", default_value_t = 3, value_parser = counted(1, 6))]
    pub(crate) sg_degree: usize,
    /// Equation error: where theta comes from.
    #[arg(long, value_enum, default_value_t = ThetaArg::Auto)]
    pub(crate) theta: ThetaArg,
    /// Lags summed by the colored-residual correction (default ceil(sqrt(N)); 0 to 10000000,
    /// clipped to N - 1).
    #[arg(long, value_name = "L", value_parser = counted(0, sensitivity::MAX_SAMPLES as u64))]
    pub(crate) lags: Option<usize>,
    /// Least-squares backend.
    #[arg(long, value_enum, default_value_t = SolverArg::Faer)]
    pub(crate) solver: SolverArg,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    pub(crate) json: bool,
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
    let mut outputs = Outputs::plan(&[("--out-params", a.out_params.as_ref())])?;
    if a.schedule.len() != a.data.len() {
        bail!(
            "{} --schedule and {} --data: give them in pairs, one schedule per data file",
            a.schedule.len(),
            a.data.len()
        );
    }
    let output_set = a.observe.output_set()?;
    let file = a.params.load()?;
    let fit = match a.method {
        MethodArg::EquationError => {
            if !output_set.is_report() {
                bail!(
                    "--method equation-error solves the dynamics for the forces from omega2, v1, v3 and their derivatives, \
                     so it cannot use --outputs {output_set}: use --method output-error, which fits the simulated outputs \
                     to any sensor set"
                );
            }
            if a.schedule.len() > 1 {
                bail!("--method equation-error fits one experiment: use --method output-error for several");
            }
            if a.initial_state.is_some_and(|m| m != InitialArg::Known) || a.observe.initial_depth.is_some() {
                bail!("--initial-state trim/estimate and --initial-depth are options of --method output-error");
            }
            if parse_parameters("--estimate", &a.estimate)? != glider_model::Parameter::SIX {
                bail!("--estimate: equation error estimates the six K's; use --method output-error for a subset");
            }
            equation_error(a, &file, solver)?
        }
        MethodArg::OutputError => identify_oe::run(a, &file, &output_set, solver)?,
    };
    let id = &fit.id;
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
    if a.out_params.is_some() {
        let mut fitted = file.clone();
        for (name, x) in id.names.iter().zip(&id.estimate) {
            if let Ok(p) = name.parse::<glider_model::Parameter>() {
                *p.slot(&mut fitted.vehicle, &mut fitted.hydrodynamics) = *x;
            }
        }
        // The standard errors go with the estimates (the colored-residual ones, which hold for
        // correlated residuals), so that `glider design --prior fit.toml` can use them.
        let se =
            id.names.iter().zip(&id.std_error_corrected).filter(|(n, _)| n.parse::<glider_model::Parameter>().is_ok());
        fitted.std_error = Some(se.map(|(n, s)| (n.clone(), *s)).collect());
        outputs.put("--out-params", fitted.to_toml_string().into_bytes());
    }
    outputs.commit()?;
    report(a, &fit)
}

/// An identification and what the report says about its experiments.
pub(crate) struct Fit {
    /// The result.
    pub id: Identification,
    /// The duration of the (first) experiment (s).
    pub duration: f64,
    /// Where the initial state came from, in words.
    pub source: String,
    /// The initial state of each experiment (JSON objects).
    pub initial: Vec<serde_json::Value>,
    /// The noise of the outputs: fixed or estimated standard deviations.
    pub outputs: serde_json::Value,
    /// `known`, `trim` or `estimate`.
    pub initial_state: &'static str,
}

/// The JSON of an initial state.
pub(crate) fn initial_json(source: &str, y0: &SVector<f64, 6>, fills0: (f64, f64)) -> serde_json::Value {
    json!({
        "source": source,
        "theta": y0[2],
        "omega2": y0[3],
        "v1": y0[4],
        "v3": y0[5],
        "depth": y0[1],
        "fore_fill": fills0.0,
        "aft_fill": fills0.1,
    })
}

/// The equation-error method from (Omega2, v1, v3), and output error started from it.
pub(crate) fn equation_error_method(a: &Args, lags: LagWindow) -> Result<EquationError> {
    Ok(EquationError {
        differentiator: SavitzkyGolay::new(a.sg_half_width, a.sg_degree)?,
        theta: match a.theta {
            ThetaArg::Auto => ThetaSource::Auto,
            ThetaArg::Integrated => ThetaSource::Integrated,
            ThetaArg::Measured => ThetaSource::Measured,
        },
        lags,
    })
}

/// The problem of `glider identify --method equation-error`, or of an equation-error start.
pub(crate) fn measured_problem(
    a: &Args,
    file: &glider_model::VehicleFile,
) -> Result<(IdentProblem, Measurements, &'static str)> {
    let engines = file.require_engines()?;
    let schedule = Schedule::from_csv_path(&a.schedule[0], engines.capacity)?;
    let data = Measurements::from_csv_path(&a.data[0])?;
    let t_end = duration(a, data.last_time(), &a.data[0])?;
    if a.theta == ThetaArg::Measured && data.theta.is_none() {
        bail!("--theta measured: {} has no theta column", a.data[0].display());
    }
    let (y0, fills0, source) = initial_state(a, file, &data)?;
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
    data.check_fills(|t| fills.fills(t), 1e-6, &format!("--schedule {}", a.schedule[0].display()))?;
    Ok((problem, data, source))
}

/// The duration of an experiment whose data end at `last`: --duration, checked, or `last`.
pub(crate) fn duration(a: &Args, last: f64, data: &std::path::Path) -> Result<f64> {
    Ok(match a.duration {
        Some(t) if !(t.is_finite() && t > 0.0) => {
            bail!("--duration {}: must be a positive time in s", ballast_actuator::show_number(t))
        }
        Some(t) if t > last * (1.0 + 1e-12) => bail!(
            "--duration {t} s runs past the data ({} ends at t = {last} s): what the input does after {last} s \
             would not be identified from; give --duration {last} or data that cover the run",
            data.display()
        ),
        Some(t) => t,
        None => last,
    })
}

fn equation_error<S: LeastSquares>(a: &Args, file: &glider_model::VehicleFile, solver: &S) -> Result<Fit> {
    let (problem, data, source) = measured_problem(a, file)?;
    let ee = equation_error_method(a, a.lags.map_or(LagWindow::Auto, LagWindow::Lags))?;
    let id = ee.identify(&problem, &data, solver)?;
    Ok(Fit {
        duration: problem.t_end,
        source: source.to_string(),
        initial: vec![initial_json(source, &problem.y0, problem.fills0)],
        outputs: json!({ "names": ["omega2", "v1", "v3"], "noise": null }),
        initial_state: "known",
        id,
    })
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
        bail!("--initial-theta-deg: {} has a t = 0 row with theta, which gives the initial pitch", a.data[0].display());
    }
    if row_fills.is_some() && flag_fills.is_some() {
        bail!("--initial-fills: {} has a t = 0 row with the fills, which give the initial fills", a.data[0].display());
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

fn report(a: &Args, fit: &Fit) -> Result<()> {
    let id = &fit.id;
    let named = |what: &'static str, v: &[f64]| -> Vec<(String, f64)> {
        id.names.iter().zip(v).map(|(n, x)| (format!("{what} of {n}"), *x)).collect()
    };
    crate::common::ensure_finite(
        id.method,
        named("the estimate", &id.estimate)
            .into_iter()
            .chain(named("the standard error", &id.std_error))
            .chain(named("the corrected standard error", &id.std_error_corrected))
            .chain(id.residual_names.iter().zip(&id.residual_rms).map(|(n, r)| (format!("the {n} residual rms"), *r)))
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
            "outputs": fit.outputs,
            "samples": id.samples,
            "iterations": id.iterations,
            "converged": id.converged,
            "cost": id.cost,
            "lags": id.lags,
            "duration": fit.duration,
            "initial_state": fit.initial_state,
            "initial": fit.initial[0],
            "experiments": fit.initial,
        }));
    }
    let data: Vec<String> = a.data.iter().map(|d| d.display().to_string()).collect();
    outln!(
        "{} identification from {} ({} samples, {} s; initial state {}: {})",
        id.method,
        data.join(", "),
        id.samples,
        fit.duration,
        fit.initial_state,
        fit.source
    )?;
    outln!("  {:<10} {:>14} {:>14} {:>14}", "param", "estimate", "std error", "corrected")?;
    for i in 0..id.names.len() {
        outln!(
            "  {:<10} {:>14.6} {:>14.6e} {:>14.6e}",
            id.names[i],
            id.estimate[i],
            id.std_error[i],
            id.std_error_corrected[i]
        )?;
    }
    let rms: Vec<String> =
        id.residual_names.iter().zip(&id.residual_rms).map(|(n, r)| format!("{n} {r:.4e}")).collect();
    outln!("  residual rms: {}", rms.join(", "))?;
    outln!("  iterations {}, converged {}, correction lags {}", id.iterations, id.converged, id.lags)?;
    Ok(())
}
