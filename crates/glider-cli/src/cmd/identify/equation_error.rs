//! `glider identify --method equation-error`: the report's method from Omega2, v1, v3.
use crate::cmd::identify::args::Args;
use crate::cmd::identify::fit::{Fit, equation_error_method, initial_json, measured_problem};
use anyhow::Result;
use lsq_ident::{LagWindow, LeastSquares};
use serde_json::json;

/// Runs equation error on the first `--schedule/--data` pair.
pub(crate) fn run<S: LeastSquares>(a: &Args, file: &glider_model::VehicleFile, solver: &S) -> Result<Fit> {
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
