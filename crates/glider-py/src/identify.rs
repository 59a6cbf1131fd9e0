//! `identify`: the hydrodynamic coefficients from measured (Omega2, v1, v3) by equation error
//! or output error, the report of `glider identify --json`.
use crate::flight::{Columns, columns_csv};
use crate::vehicle::{ScheduleText, VehicleText, load_schedule, load_vehicle};
use crate::{Done, bad, detached, read_file, value, within};
use glider_model::GlideSpec;
use glider_model::steady::{steady_glide, twin_fills};
use lsq_ident::{
    EquationError, FaerSvd, IdentProblem, Identification, LagWindow, LeastSquares, Measurements, NalgebraSvd,
    NoiseWeighting, OutputError, SavitzkyGolay, ThetaSource,
};
use nalgebra::SVector;
use pyo3::prelude::*;
use sensitivity::NoiseModel;

/// What `identify` takes besides the vehicle, the schedule and the data (see `glider identify
/// --help`; the names are its flags').
#[derive(Debug, Clone, FromPyObject)]
#[pyo3(from_item_all)]
pub(crate) struct Options {
    method: String,
    duration: Option<f64>,
    glide_angle_deg: f64,
    speed: f64,
    start: String,
    noise: Option<Vec<f64>>,
    rtol: f64,
    atol: f64,
    max_iterations: usize,
    sg_half_width: usize,
    sg_degree: usize,
    theta: String,
    lags: Option<usize>,
    solver: String,
}

/// Identifies the coefficients from data (a CSV path or columns with at least t, omega2, v1,
/// v3); the initial state comes from the data's row at t = 0 when it has theta and the fills
/// (as `simulate` writes), else from the steady glide of `glide_angle_deg` and `speed`.
#[pyfunction]
pub(crate) fn identify(
    py: Python<'_>,
    vehicle: VehicleText,
    schedule: ScheduleText,
    path: Option<String>,
    columns: Option<Columns>,
    options: Options,
) -> PyResult<Py<PyAny>> {
    detached(py, move || {
        let data = match (&path, &columns) {
            (Some(p), None) => read_file(p, Measurements::from_csv_path)?.0,
            (None, Some(c)) => Measurements::from_csv_str(&columns_csv("data", c, &[])?, "data").map_err(value)?,
            _ => return Err(bad("give the data as a path or as columns".into())),
        };
        match options.solver.as_str() {
            "faer" => run(&vehicle, &schedule, &data, &options, &FaerSvd::new()),
            "nalgebra" => run(&vehicle, &schedule, &data, &options, &NalgebraSvd::new()),
            other => Err(bad(format!("solver `{other}`: expected faer or nalgebra"))),
        }
    })
}

fn run<S: LeastSquares>(
    v: &VehicleText,
    s: &ScheduleText,
    data: &Measurements,
    o: &Options,
    solver: &S,
) -> Done<serde_json::Value> {
    let file = load_vehicle(v)?;
    let engines = file.require_engines().map_err(value)?;
    let schedule = load_schedule(s, engines.capacity)?;
    let last = data.last_time();
    let t_end = match o.duration {
        Some(t) if !(t.is_finite() && t > 0.0) => {
            return Err(bad(format!("duration {t}: must be a positive time in s")));
        }
        Some(t) if t > last * (1.0 + 1e-12) => {
            return Err(bad(format!("duration {t} s runs past the data ({} ends at t = {last} s)", data.source)));
        }
        Some(t) => t,
        None => last,
    };
    // The initial state: the data's t = 0 row, or the steady glide for what it leaves out.
    let row = data.initial;
    let (theta, fills, y) = match row.and_then(|r| r.theta.zip(r.fills).map(|(th, f)| (th, f, r.y))) {
        Some(known) => known,
        None => {
            let context = "initial steady glide";
            let g = steady_glide(
                &file.vehicle,
                &file.hydrodynamics,
                o.glide_angle_deg.to_radians(),
                GlideSpec::Speed(o.speed),
            )
            .map_err(|e| within(context, e))?;
            let fills = twin_fills(&file.vehicle, &engines, &g).map_err(|e| within(context, e))?;
            (row.and_then(|r| r.theta).unwrap_or(g.theta), fills, row.map_or([0.0, g.v1, g.v3], |r| r.y))
        }
    };
    let y0 = SVector::<f64, 6>::from([0.0, 0.0, theta, y[0], y[1], y[2]]);
    let problem = IdentProblem::new(file.vehicle, file.hydrodynamics, engines, schedule, y0, fills, t_end)
        .map_err(|e| within("identification problem", e))?;
    let trajectory = problem.fills().map_err(value)?;
    data.check_fills(|t| trajectory.fills(t), 1e-6, &format!("schedule {}", s.1)).map_err(value)?;
    let lags = o.lags.map_or(LagWindow::Auto, LagWindow::Lags);
    let ee = EquationError {
        differentiator: SavitzkyGolay::new(o.sg_half_width, o.sg_degree).map_err(value)?,
        theta: match o.theta.as_str() {
            "auto" => ThetaSource::Auto,
            "integrated" => ThetaSource::Integrated,
            "measured" => ThetaSource::Measured,
            other => return Err(bad(format!("theta `{other}`: expected auto, integrated or measured"))),
        },
        lags,
    };
    let id: Identification = match o.method.as_str() {
        "equation-error" | "equation_error" => ee.identify(&problem, data, solver).map_err(value)?,
        "output-error" | "output_error" => {
            let noise = match &o.noise {
                None => NoiseWeighting::Estimated,
                Some(n) => {
                    let [s1, s2, s3] = n[..] else {
                        return Err(bad("noise: expected three values (Omega2, v1, v3)".into()));
                    };
                    NoiseWeighting::Fixed(NoiseModel::new([s1, s2, s3]).map_err(value)?)
                }
            };
            let oe = OutputError {
                rtol: o.rtol,
                atol: o.atol,
                max_iterations: o.max_iterations,
                noise,
                lags,
                ..OutputError::default()
            };
            let start = match o.start.as_str() {
                "params" => problem.clone(),
                "equation-error" | "equation_error" => {
                    let e = ee.identify(&problem, data, solver).map_err(|e| within("equation-error start", e))?;
                    problem.with_hydro(e.hydro(&problem.hydro))
                }
                other => return Err(bad(format!("start `{other}`: expected params or equation-error"))),
            };
            oe.identify(&start, data, solver).map_err(value)?
        }
        other => return Err(bad(format!("method `{other}`: expected equation-error or output-error"))),
    };
    let mut out = serde_json::to_value(&id).map_err(value)?;
    // The CLI's key for the names.
    if let Some(names) = out.as_object_mut().and_then(|m| m.remove("names")) {
        out["parameters"] = names;
    }
    out["duration"] = t_end.into();
    out["initial"] = serde_json::json!({
        "theta": y0[2], "omega2": y0[3], "v1": y0[4], "v3": y0[5], "fore_fill": fills.0, "aft_fill": fills.1,
    });
    Ok(out)
}
