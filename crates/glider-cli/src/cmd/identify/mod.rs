//! `glider identify`: hydrodynamic coefficients from measured outputs, by the report's
//! equation error (from Omega2, v1, v3) or by output error (maximum likelihood, any sensor
//! set, one or several experiments), with conventional and colored-residual corrected standard
//! errors (the `lsq-ident` README, "Identification").
mod args;
mod equation_error;
mod fit;
mod output_error;

use crate::common::{Outputs, print_json};
use crate::observe::{InitialArg, parse_parameters};
use anyhow::{Result, bail};
pub use args::Args;
use args::{MethodArg, SolverArg};
use fit::Fit;
use lsq_ident::{FaerSvd, LeastSquares, NalgebraSvd};
use serde_json::json;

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
            equation_error::run(a, &file, solver)?
        }
        MethodArg::OutputError => output_error::run(a, &file, &output_set, solver)?,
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
