//! `steady`, `simulate` and `fisher`: the steady glide, a run under a schedule and the Fisher
//! information of a schedule, from the exact steady glide as the CLI starts them.
use crate::vehicle::{ScheduleData, VehicleData};
use crate::{Done, bad, detached, to_json, to_py, value, within};
use ballast_actuator::FillTrajectory;
use glider_model::integrate::{Dop853, Dopri5, Integrator, Rk4};
use glider_model::report::SteadyReport;
use glider_model::simulate::{output_grid, run as simulate_planar};
use glider_model::six_dof::trajectory::{HEADER_3D, run as simulate_3d};
use glider_model::six_dof::{SixDofSection, TwinGlider3d, from_planar};
use glider_model::steady::{SteadyGlide, steady_glide, twin_fills};
use glider_model::{GlideSpec, Parameter, TwinEngineGlider, VehicleFile};
use pyo3::prelude::*;
use sensitivity::{Experiment, ExperimentSpec, FisherReport, InitialCondition, InitialState, OutputSet, Sensors};

/// The steady glide at `glide_angle_deg` (deg) with the speed (m/s) or the excess mass (kg).
#[pyfunction]
#[pyo3(signature = (vehicle, glide_angle_deg, speed=None, excess_mass=None))]
pub(crate) fn steady(
    py: Python<'_>,
    vehicle: VehicleData,
    glide_angle_deg: f64,
    speed: Option<f64>,
    excess_mass: Option<f64>,
) -> PyResult<Py<PyAny>> {
    let file = vehicle.file;
    let spec = match (speed, excess_mass) {
        (Some(v), None) => GlideSpec::Speed(v),
        (None, Some(m)) => GlideSpec::ExcessMass(m),
        _ => return Err(bad("give either speed or excess_mass".into()).into()),
    };
    let report = to_json(&SteadyReport::new(&file, glide_angle_deg, spec).map_err(value)?)?;
    Ok(to_py(py, &report)?.unbind())
}

/// The initial steady glide of every run, and the fills that hold it.
fn initial_glide(file: &VehicleFile, glide_angle_deg: f64, speed: f64) -> Done<(SteadyGlide, (f64, f64))> {
    let context = "initial steady glide";
    let engines = file.require_engines().map_err(value)?;
    let glide = steady_glide(&file.vehicle, &file.hydrodynamics, glide_angle_deg.to_radians(), GlideSpec::Speed(speed))
        .map_err(|e| within(context, e))?;
    let fills = twin_fills(&file.vehicle, &engines, &glide).map_err(|e| within(context, e))?;
    Ok((glide, fills))
}

fn positive_duration(duration: f64) -> Done<()> {
    if !(duration.is_finite() && duration > 0.0) {
        return Err(bad(format!("duration {duration}: must be a positive time in s")));
    }
    Ok(())
}

/// Simulates the vehicle under `schedule` (or at the trim fills without one) for `duration`
/// (s) from the steady glide; returns the trajectory as JSON [name, values] pairs in the order
/// of the CSV header of `glider simulate`. `dt` is the output interval (s); `step` the fixed step of `rk4` or the
/// largest step of the adaptive methods (s).
#[pyfunction]
#[pyo3(signature = (vehicle, schedule, duration, dt, model, integrator, step, rtol, atol, glide_angle_deg, speed, rp2, heading_deg))]
pub(crate) fn simulate(
    py: Python<'_>,
    vehicle: VehicleData,
    schedule: Option<ScheduleData>,
    duration: f64,
    dt: f64,
    model: &str,
    integrator: &str,
    step: Option<f64>,
    rtol: f64,
    atol: f64,
    glide_angle_deg: f64,
    speed: f64,
    rp2: f64,
    heading_deg: f64,
) -> PyResult<Py<PyAny>> {
    let model = model.to_string();
    let integrator = integrator.to_string();
    detached(py, move || {
        let file = vehicle.file;
        let engines = file.require_engines().map_err(value)?;
        let (glide, fills0) = initial_glide(&file, glide_angle_deg, speed)?;
        let fills = match &schedule {
            Some(s) => FillTrajectory::new(&s.at_capacity(engines.capacity)?, fills0, duration)
                .map_err(|e| within("duration", e))?,
            None => {
                positive_duration(duration)?;
                FillTrajectory::constant(fills0, duration)
            }
        };
        let grid = output_grid(duration, dt).map_err(|e| within("duration and dt", e))?;
        let job = Job { file: &file, engines, glide: &glide, fills: &fills, grid: &grid, rp2, heading_deg };
        let planar = match model.as_str() {
            "planar" => true,
            "six-dof" | "six_dof" => false,
            other => return Err(bad(format!("model `{other}`: expected `planar` or `six-dof`"))),
        };
        match integrator.as_str() {
            "adaptive" | "dop853" => {
                let mut d = Dop853::new(rtol, atol).map_err(value)?;
                if let Some(h) = step {
                    d = d.with_max_step(h).map_err(value)?;
                }
                job.columns(planar, &d)
            }
            "dopri5" => {
                let mut d = Dopri5::new(rtol, atol).map_err(value)?;
                if let Some(h) = step {
                    d = d.with_max_step(h).map_err(value)?;
                }
                job.columns(planar, &d)
            }
            "rk4" => {
                let h = step.ok_or_else(|| bad("integrator rk4 needs step (the fixed step in s)".into()))?;
                job.columns(planar, &Rk4::new(h).map_err(value)?)
            }
            other => Err(bad(format!("integrator `{other}`: expected adaptive, dop853, dopri5 or rk4"))),
        }
    })
}

/// One run, generic over the integrator.
struct Job<'a> {
    file: &'a VehicleFile,
    engines: ballast_actuator::TwinEngines,
    glide: &'a SteadyGlide,
    fills: &'a FillTrajectory,
    grid: &'a [f64],
    rp2: f64,
    heading_deg: f64,
}

impl Job<'_> {
    /// The trajectory as JSON columns named by the CSV header.
    fn columns<I: Integrator>(&self, planar: bool, integ: &I) -> Done<serde_json::Value> {
        // The planar columns are the first eleven of the 6-DOF header.
        let (columns, rows): (usize, Vec<Vec<f64>>) = if planar {
            let f = self.file;
            let glider = TwinEngineGlider { vehicle: f.vehicle, engines: self.engines, hydro: f.hydrodynamics };
            let (samples, _) =
                simulate_planar(&glider, self.fills, &self.glide.twin_state(), self.grid, integ).map_err(value)?;
            let row = |s: &glider_model::simulate::Sample| {
                let mut r = vec![s.t];
                r.extend(s.state);
                r.extend([s.alpha, s.speed, s.fills.0, s.fills.1]);
                r
            };
            (11, samples.iter().map(row).collect())
        } else {
            for (name, v) in [("rp2", self.rp2), ("heading_deg", self.heading_deg)] {
                if !v.is_finite() {
                    return Err(bad(format!("{name} {v}: must be finite")));
                }
            }
            let (vehicle, hydro) = SixDofSection::resolve(self.file);
            let glider = TwinGlider3d { vehicle, engines: self.engines, hydro, rp2: self.rp2 };
            let y0 = from_planar(&self.glide.twin_state(), self.heading_deg.to_radians());
            let (samples, _) = simulate_3d(&glider, self.fills, &y0, self.grid, integ).map_err(value)?;
            (17, samples.iter().map(|s| s.columns().to_vec()).collect())
        };
        // [name, values] pairs, in the order of the CSV header.
        let pairs: Vec<(&str, Vec<f64>)> = HEADER_3D
            .split(',')
            .take(columns)
            .enumerate()
            .map(|(k, name)| (name, rows.iter().map(|r| r[k]).collect()))
            .collect();
        to_json(&pairs)
    }
}

/// What `fisher` takes besides the vehicle, the schedule and the duration: the flags of
/// `glider fisher`, by their Python names (one place to add the new ones). `outputs` is a
/// comma-separated list with one `noise` standard deviation each (default: omega2, v1, v3 with
/// 1e-3, 5e-3, 5e-3); `initial_state` is `known`, `trim` (the steady glide of
/// `glide_angle_deg` and `speed`, its fills following the coefficients) or `estimate`;
/// `initial_depth` (m) the depth at t = 0 when known.
#[derive(Debug, Clone, FromPyObject)]
#[pyo3(from_item_all)]
pub(crate) struct FisherOptions {
    sample_interval: f64,
    outputs: String,
    noise: Option<Vec<f64>>,
    parameters: Vec<String>,
    initial_state: String,
    initial_depth: Option<f64>,
    glide_angle_deg: f64,
    speed: f64,
    rtol: f64,
    atol: f64,
}

/// The Fisher information of `schedule` over `duration` (s), the report of `glider fisher
/// --json`.
#[pyfunction]
pub(crate) fn fisher(
    py: Python<'_>,
    vehicle: VehicleData,
    schedule: ScheduleData,
    duration: f64,
    options: FisherOptions,
) -> PyResult<Py<PyAny>> {
    let o = options;
    detached(py, move || {
        let file = vehicle.file;
        let engines = file.require_engines().map_err(value)?;
        let (glide, fills0) = initial_glide(&file, o.glide_angle_deg, o.speed)?;
        let sched = schedule.at_capacity(engines.capacity)?;
        let sensors = sensors(&o.outputs, o.noise)?;
        let initial = initial_state_of(&o.initial_state)?;
        if let Some(d) = o.initial_depth.filter(|d| !d.is_finite()) {
            return Err(bad(format!("initial_depth {d}: must be a finite depth in m")));
        }
        let params: Vec<Parameter> = o
            .parameters
            .iter()
            .map(|s| s.trim().parse::<Parameter>().map_err(|e| within("parameters", e)))
            .collect::<Done<_>>()?;
        positive_duration(duration)?;
        let mut y0 = glide.twin_state();
        y0[1] = o.initial_depth.unwrap_or(0.0);
        let spec = ExperimentSpec {
            sensors,
            parameters: params,
            sample_interval: Some(o.sample_interval),
            initial_depth: o.initial_depth,
            initial: match initial {
                InitialState::Known => InitialCondition::Known { y0, fills: fills0 },
                // A trim start is known by its glide (as `glider fisher` without --initial-fills).
                InitialState::Trim => {
                    InitialCondition::TrimAtGlide { xi: o.glide_angle_deg.to_radians(), speed: o.speed }
                }
                InitialState::Estimate => InitialCondition::Estimate { y0, fills: fills0 },
            },
        };
        let exp = Experiment::from_file(&file)
            .and_then(|e| e.with_spec(&spec))
            .map_err(value)?
            .with_integrator(Dop853::new(o.rtol, o.atol).map_err(value)?);
        to_json(&FisherReport::compute(&exp, &sched, &y0, fills0, duration).map_err(value)?)
    })
}

/// The sensors of `outputs` (comma separated) with one noise standard deviation each; the
/// default outputs omega2, v1, v3 take 1e-3, 5e-3, 5e-3 without `noise`.
pub(crate) fn sensors(outputs: &str, noise: Option<Vec<f64>>) -> Done<Sensors> {
    let set: OutputSet = outputs.parse().map_err(|e| within(&format!("outputs {outputs}"), e))?;
    let sigma = match noise {
        Some(n) => n,
        None if set.is_report() => vec![1e-3, 5e-3, 5e-3],
        None => {
            return Err(bad(format!(
                "noise: give one standard deviation per output of {set} (in their units: rad, m, m/s, rad/s)"
            )));
        }
    };
    if sigma.len() != set.outputs().len() {
        return Err(bad(format!(
            "noise: {} values for the {} outputs {set}: give one standard deviation per output",
            sigma.len(),
            set.outputs().len()
        )));
    }
    Sensors::new(set, &sigma).map_err(|e| within("noise", e))
}

/// `known`, `trim` or `estimate`.
pub(crate) fn initial_state_of(name: &str) -> Done<InitialState> {
    match name {
        "known" => Ok(InitialState::Known),
        "trim" => Ok(InitialState::Trim),
        "estimate" => Ok(InitialState::Estimate),
        other => Err(bad(format!("initial_state {other}: expected known, trim or estimate"))),
    }
}
