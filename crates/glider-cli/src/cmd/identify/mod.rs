//! `glider identify`: hydrodynamic coefficients from measured outputs, by the report's
//! equation error (from Omega2, v1, v3) or by output error (maximum likelihood, any sensor
//! set, one or several experiments), with conventional and colored-residual corrected standard
//! errors (the `lsq-ident` README, "Identification"). The flags map onto an
//! [`IdentifyRequest`], which the library runs.
mod args;
mod slocum;

use crate::common::{Outputs, parse_list, print_json};
use crate::observe::parse_parameters;
use anyhow::{Result, bail};
pub use args::Args;
use args::{MethodArg, ModelArg, SolverArg, StartArg, ThetaArg};
use lsq_ident::{
    EquationError, ExperimentInput, FaerSvd, IdentifyReport, IdentifyRequest, InitialRequest, LagWindow, LeastSquares,
    MethodChoice, NalgebraSvd, SavitzkyGolay, Source, StartFrom, ThetaSource,
};

/// Runs the command.
pub fn run(a: Args) -> Result<()> {
    match (a.model, a.solver) {
        (ModelArg::Report, SolverArg::Faer) => run_with(&a, &FaerSvd::new()),
        (ModelArg::Report, SolverArg::Nalgebra) => run_with(&a, &NalgebraSvd::new()),
        (ModelArg::Slocum, SolverArg::Faer) => slocum::run(&a, &FaerSvd::new()),
        (ModelArg::Slocum, SolverArg::Nalgebra) => slocum::run(&a, &NalgebraSvd::new()),
    }
}

/// The request the flags make.
fn request(a: &Args) -> Result<IdentifyRequest> {
    if a.schedule.is_empty() || a.data.is_empty() {
        bail!("the report's glider needs --schedule S.csv and --data meas.csv (a Slocum log: --model slocum)");
    }
    if !a.dbd.is_empty() {
        bail!("--dbd: the Slocum's binary files drive --model slocum, not the report's glider");
    }
    let Some(method) = a.method else { bail!("--method: give equation-error or output-error") };
    if a.schedule.len() != a.data.len() {
        bail!(
            "{} --schedule and {} --data: give them in pairs, one schedule per data file",
            a.schedule.len(),
            a.data.len()
        );
    }
    let outputs = a.observe.output_set()?;
    let method = match method {
        MethodArg::EquationError => MethodChoice::EquationError,
        MethodArg::OutputError => MethodChoice::OutputError,
    };
    let experiments = a
        .schedule
        .iter()
        .zip(&a.data)
        .map(|(s, d)| ExperimentInput { schedule: Source::Path(s.clone()), data: Source::Path(d.clone()) })
        .collect();
    let fills = match &a.initial_fills {
        Some(text) => {
            let v = parse_list("--initial-fills", text)?;
            let [f, af] = v[..] else { bail!("--initial-fills: expected two values F,A [kg]") };
            Some((f, af))
        }
        None => None,
    };
    let noise = match &a.noise {
        Some(text) => Some(a.observe.sensors(Some(text))?.sigma().to_vec()),
        None => None,
    };
    Ok(IdentifyRequest {
        outputs,
        noise,
        estimate: parse_parameters("--estimate", a.estimate.as_deref().unwrap_or("k_l0,k_l,k_d0,k_d,k_m0,k_m"))?,
        initial: InitialRequest {
            state: a.initial_state.map(Into::into),
            theta_deg: a.initial_theta_deg,
            fills,
            depth: a.observe.depth()?,
            glide_angle_deg: a.initial.glide_angle_deg,
            speed: a.initial.speed,
        },
        duration: a.duration,
        start: match a.start {
            StartArg::Params => StartFrom::Params,
            StartArg::EquationError => StartFrom::EquationError,
        },
        rtol: a.rtol,
        atol: a.atol,
        max_iterations: a.max_iterations,
        equation_error: EquationError {
            differentiator: SavitzkyGolay::new(a.sg_half_width, a.sg_degree)?,
            theta: match a.theta {
                ThetaArg::Auto => ThetaSource::Auto,
                ThetaArg::Integrated => ThetaSource::Integrated,
                ThetaArg::Measured => ThetaSource::Measured,
            },
            lags: LagWindow::Auto,
        },
        lags: a.lags.map_or(LagWindow::Auto, LagWindow::Lags),
        ..IdentifyRequest::new(method, experiments)
    })
}

fn run_with<S: LeastSquares>(a: &Args, solver: &S) -> Result<()> {
    let mut outputs = Outputs::plan(&[("--out-params", a.out_params.as_ref())])?;
    let request = request(a)?;
    let file = a.params.load()?;
    let fit = request.run(&file, solver, &mut |w| eprintln!("warning: {w}"))?;
    if a.out_params.is_some() {
        outputs.put("--out-params", fit.fitted.to_toml_string().into_bytes());
    }
    outputs.commit()?;
    report(a, &fit.report)
}

fn report(a: &Args, report: &IdentifyReport) -> Result<()> {
    if a.json {
        return print_json(&serde_json::to_value(report)?);
    }
    let r = &report.identification;
    let data: Vec<String> = a.data.iter().map(|d| d.display().to_string()).collect();
    outln!(
        "{} identification from {} ({} samples, {} s; initial state {}: {})",
        r.method,
        data.join(", "),
        r.samples,
        report.duration,
        report.initial_state,
        report.initial.source
    )?;
    outln!("  {:<10} {:>14} {:>14} {:>14}", "param", "estimate", "std error", "corrected")?;
    for i in 0..r.names.len() {
        outln!(
            "  {:<10} {:>14.6} {:>14.6e} {:>14.6e}",
            r.names[i],
            r.estimate[i],
            r.std_error[i],
            r.std_error_corrected[i]
        )?;
    }
    let rms: Vec<String> = r.residual_names.iter().zip(&r.residual_rms).map(|(n, x)| format!("{n} {x:.4e}")).collect();
    outln!("  residual rms: {}", rms.join(", "))?;
    outln!("  iterations {}, converged {}, correction lags {}", r.iterations, r.converged, r.lags)?;
    Ok(())
}
