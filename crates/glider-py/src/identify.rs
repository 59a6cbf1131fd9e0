//! `identify`: the hydrodynamic coefficients from measured outputs by equation error or output
//! error, one or several experiments: the keywords map onto the library's `IdentifyRequest`,
//! the one `glider identify` runs, and the result is its report (`glider identify --json`).
use crate::errors::keywords;
use crate::vehicle::{ScheduleData, VehicleData};
use crate::{Done, Failure, bad, detached, one_line, value, within};
use glider_model::Parameter;
use lsq_ident::{
    EquationError, ExperimentInput, FaerSvd, IdentError, IdentifyRequest, InitialRequest, InitialState, LagWindow,
    LeastSquares, MethodChoice, NalgebraSvd, OutputSet, SavitzkyGolay, Source, StartFrom, ThetaSource,
};
use numpy::PyReadonlyArray1;
use pyo3::prelude::*;

/// What `identify` takes besides the vehicle and the experiments (see `glider identify
/// --help`; the names are its flags').
#[derive(Debug, Clone, FromPyObject)]
#[pyo3(from_item_all)]
pub(crate) struct Options {
    method: String,
    outputs: Vec<String>,
    noise: Option<Vec<f64>>,
    estimate: Vec<String>,
    initial_state: Option<String>,
    initial_theta_deg: Option<f64>,
    initial_fills: Option<(f64, f64)>,
    initial_depth: Option<f64>,
    duration: Option<f64>,
    glide_angle_deg: f64,
    speed: f64,
    start: String,
    rtol: f64,
    atol: f64,
    max_iterations: usize,
    sg_half_width: usize,
    sg_degree: usize,
    theta: String,
    lags: Option<usize>,
    solver: String,
}

/// One experiment as Python passes it: the schedule, and the data as a path or as columns
/// (float64 numpy arrays).
type Experiment<'py> = (ScheduleData, Option<String>, Option<Vec<(String, PyReadonlyArray1<'py, f64>)>>);

/// Identifies the coefficients from the experiments; returns the report, the warnings (as the
/// CLI prints them on stderr) and the vehicle file with the estimates (TOML text, as
/// `--out-params` writes it).
#[pyfunction]
pub(crate) fn identify(
    py: Python<'_>,
    vehicle: VehicleData,
    experiments: Vec<Experiment<'_>>,
    options: Options,
) -> PyResult<Py<PyAny>> {
    // The arrays are copied while the interpreter is attached (no Python thread can change
    // them meanwhile); the fit runs detached.
    let several = experiments.len() > 1;
    let mut inputs = Vec::new();
    for (k, (schedule, path, columns)) in experiments.iter().enumerate() {
        let name = if several { format!("data[{}]", k + 1) } else { "data".to_string() };
        let data = match (path, columns) {
            (Some(p), None) => Source::Path(p.into()),
            (None, Some(c)) => {
                let mut copied = Vec::with_capacity(c.len());
                for (n, a) in c {
                    copied.push((
                        n.clone(),
                        a.as_slice().map_err(|e| crate::bad(format!("{name}: column `{n}`: {e}")))?.to_vec(),
                    ));
                }
                Source::Columns { columns: copied, name }
            }
            _ => return Err(bad(format!("{name}: give the data as a path or as columns")).into()),
        };
        let schedule = schedule.as_input();
        inputs.push(ExperimentInput { schedule, data });
    }
    detached(py, move || {
        let request = request(&options, inputs)?;
        let file = vehicle.file;
        let mut warnings = Vec::new();
        let fit = match options.solver.as_str() {
            "faer" => run(&request, &file, &FaerSvd::new(), &mut warnings),
            "nalgebra" => run(&request, &file, &NalgebraSvd::new(), &mut warnings),
            other => Err(bad(format!("solver `{other}`: expected faer or nalgebra"))),
        }?;
        Ok(serde_json::json!({
            "report": serde_json::to_value(&fit.report).map_err(value)?,
            "warnings": warnings,
            "fitted": fit.fitted.to_toml_string(),
        }))
    })
}

fn run<S: LeastSquares>(
    request: &IdentifyRequest,
    file: &glider_model::VehicleFile,
    solver: &S,
    warnings: &mut Vec<String>,
) -> Done<lsq_ident::Identified> {
    // The library's messages name the CLI's flags; here they name the keywords.
    request.run(file, solver, &mut |w| warnings.push(keywords(&w))).map_err(|e| {
        match e {
            // A file that cannot be read is an OSError, as for every other reader.
            IdentError::Io { .. } => Failure::Io(one_line(&e)),
            e => value(e),
        }
        .map_message(keywords)
    })
}

/// The request the keywords make.
fn request(o: &Options, experiments: Vec<ExperimentInput>) -> Done<IdentifyRequest> {
    let method = match o.method.as_str() {
        "equation-error" | "equation_error" => MethodChoice::EquationError,
        "output-error" | "output_error" => MethodChoice::OutputError,
        other => return Err(bad(format!("method `{other}`: expected equation-error or output-error"))),
    };
    let outputs: OutputSet = o.outputs.join(",").parse().map_err(|e| within("outputs", e))?;
    if let Some(n) = &o.noise
        && n.len() != outputs.outputs().len()
    {
        return Err(bad(format!(
            "noise: {} values for the {} outputs {outputs}: give one standard deviation per output",
            n.len(),
            outputs.outputs().len()
        )));
    }
    let estimate = o
        .estimate
        .iter()
        .map(|s| s.trim().parse::<Parameter>().map_err(|e| within("estimate", e)))
        .collect::<Done<Vec<_>>>()?;
    let state = match o.initial_state.as_deref() {
        None => None,
        Some("known") => Some(InitialState::Known),
        Some("trim") => Some(InitialState::Trim),
        Some("estimate") => Some(InitialState::Estimate),
        Some(other) => return Err(bad(format!("initial_state `{other}`: expected known, trim or estimate"))),
    };
    let theta = match o.theta.as_str() {
        "auto" => ThetaSource::Auto,
        "integrated" => ThetaSource::Integrated,
        "measured" => ThetaSource::Measured,
        other => return Err(bad(format!("theta `{other}`: expected auto, integrated or measured"))),
    };
    let start = match o.start.as_str() {
        "params" => StartFrom::Params,
        "equation-error" | "equation_error" => StartFrom::EquationError,
        other => return Err(bad(format!("start `{other}`: expected params or equation-error"))),
    };
    Ok(IdentifyRequest {
        outputs,
        noise: o.noise.clone(),
        estimate,
        initial: InitialRequest {
            state,
            theta_deg: o.initial_theta_deg,
            fills: o.initial_fills,
            depth: o.initial_depth,
            glide_angle_deg: o.glide_angle_deg,
            speed: o.speed,
        },
        duration: o.duration,
        start,
        rtol: o.rtol,
        atol: o.atol,
        max_iterations: o.max_iterations,
        equation_error: EquationError {
            differentiator: SavitzkyGolay::new(o.sg_half_width, o.sg_degree).map_err(value)?,
            theta,
            lags: LagWindow::Auto,
        },
        lags: o.lags.map_or(LagWindow::Auto, LagWindow::Lags),
        ..IdentifyRequest::new(method, experiments)
    })
}
