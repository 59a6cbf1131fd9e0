//! The functions under test: text in, the `Debug` text of the result or the error message out.
use crate::harness::{numbers, parts};
use ballast_actuator::Schedule;
use dp_optimizer::DesignConfig;
use glider_model::integrate::{Dop853, Rk4};
use glider_model::simulate::{Sample, output_grid, run_with};
use glider_model::steady::{steady_glide, twin_fills};
use glider_model::{GlideSpec, TwinEngineGlider, VehicleFile};
use lsq_ident::{EquationError, FaerSvd, IdentProblem, LagWindow, Measurements, OutputError, SavitzkyGolay};
use myring_geometry::{FlowConditions, HullReport, Myring};
use nalgebra::SVector;
use sensitivity::{AOptimal, DOptimal, DesignCriterion, EOptimal, Experiment, NoiseModel};
use std::collections::HashMap;

fn text<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

fn arg(a: &HashMap<String, f64>, key: &str) -> Result<f64, String> {
    a.get(key).copied().ok_or_else(|| format!("no {key}"))
}

/// A count argument in `lo..=hi`, as the command line checks it.
fn count(a: &HashMap<String, f64>, key: &str, lo: f64, hi: f64) -> Result<usize, String> {
    let v = arg(a, key)?;
    if v.fract() == 0.0 && (lo..=hi).contains(&v) {
        Ok(v as usize)
    } else {
        Err(format!("{key} = {v}: not in {lo}..={hi}"))
    }
}

pub fn vehicle(t: &str) -> Result<String, String> {
    VehicleFile::from_toml_str(t, "fuzz.toml").map(|f| format!("{f:?}")).map_err(text)
}

pub fn schedule(t: &str) -> Result<String, String> {
    Schedule::from_csv_str(t, 1.0, "fuzz.csv").map(|s| format!("{s:?}")).map_err(text)
}

pub fn measurements(t: &str) -> Result<String, String> {
    Measurements::from_csv_str(t, "meas.csv").map(|m| format!("{m:?}")).map_err(text)
}

pub fn flight_log(t: &str) -> Result<String, String> {
    let map = glider_flight::ColumnMap::default();
    glider_flight::FlightLog::read(t.as_bytes(), "log.csv", &map)
        .map(|(log, report)| format!("{log:?} {report:?}"))
        .map_err(text)
}

pub fn design_config(t: &str) -> Result<String, String> {
    DesignConfig::from_toml_str(t, "design.toml").map(|c| format!("{c:?}")).map_err(text)
}

/// A vehicle so stiff (coefficients beyond 1e4, the report's are at most 132.5) that a run
/// may spend the whole 1,000,000-step budget, tens of seconds in the dev profile: integrating
/// targets skip it (the budget has its own tests).
fn stiff(file: &VehicleFile) -> bool {
    let h = &file.hydrodynamics;
    [h.k_l0, h.k_l, h.k_d0, h.k_d, h.k_m0, h.k_m, h.k_omega2].iter().any(|k| k.abs() > 1e4)
        || [file.vehicle.pitch_inertia, file.vehicle.movable_mass, file.vehicle.added_mass_axial]
            .iter()
            .any(|m| *m < 1e-2)
}

const STIFF: &str = "skipped: a stiff vehicle, bounded by the step budget";

/// A vehicle, the initial state of its steady glide and the fills that hold it.
type Start = (VehicleFile, SVector<f64, 6>, (f64, f64));

/// The vehicle, its initial steady glide and the fills that hold it.
fn glide(v: &str, a: &HashMap<String, f64>) -> Result<Start, String> {
    let file = VehicleFile::from_toml_str(v, "fuzz.toml").map_err(text)?;
    let (xi, speed) = (arg(a, "glide_angle_deg")?, arg(a, "speed")?);
    let g = steady_glide(&file.vehicle, &file.hydrodynamics, xi.to_radians(), GlideSpec::Speed(speed)).map_err(text)?;
    let engines = file.require_engines().map_err(text)?;
    let fills = twin_fills(&file.vehicle, &engines, &g).map_err(text)?;
    Ok((file, g.twin_state(), fills))
}

pub fn steady(t: &str) -> Result<String, String> {
    let p = parts(t, 2)?;
    let (_, y0, fills) = glide(p[0], &numbers(p[1])?)?;
    Ok(format!("{y0:?} {fills:?}"))
}

/// A run of a vehicle under a schedule from its steady glide, with its arguments.
struct Run3 {
    a: HashMap<String, f64>,
    file: VehicleFile,
    y0: SVector<f64, 6>,
    fills0: (f64, f64),
    engines: ballast_actuator::TwinEngines,
    sched: Schedule,
}

/// The three parts vehicle, schedule, arguments; `None` for a stiff vehicle.
fn run3(t: &str) -> Result<Option<Run3>, String> {
    let p = parts(t, 3)?;
    let a = numbers(p[2])?;
    let (file, y0, fills0) = glide(p[0], &a)?;
    if stiff(&file) {
        return Ok(None);
    }
    let engines = file.require_engines().map_err(text)?;
    let sched = Schedule::from_csv_str(p[1], engines.capacity, "fuzz.csv").map_err(text)?;
    Ok(Some(Run3 { a, file, y0, fills0, engines, sched }))
}

pub fn simulate(t: &str) -> Result<String, String> {
    let Some(Run3 { a, file, y0, fills0, engines, sched }) = run3(t)? else { return Ok(STIFF.into()) };
    let (duration, interval) = (arg(&a, "duration")?, arg(&a, "output_interval")?);
    if duration > 600.0 && duration < 1e15 || duration / interval > 1e5 && duration / interval < 1e15 {
        return Ok("skipped: longer than the fuzzing budget".into());
    }
    let fills = ballast_actuator::FillTrajectory::new(&sched, fills0, duration).map_err(text)?;
    let grid = output_grid(duration, interval).map_err(text)?;
    let glider = TwinEngineGlider { vehicle: file.vehicle, engines, hydro: file.hydrodynamics };
    let (mut rows, mut last, mut bad) = (0usize, None::<Sample>, None::<Sample>);
    let sink = |s: &Sample| {
        rows += 1;
        last = Some(*s);
        if bad.is_none() && !(s.state.iter().all(|v| v.is_finite()) && s.alpha.is_finite()) {
            bad = Some(*s);
        }
    };
    let stats = match a.get("rk4_dt") {
        Some(&h) => run_with(&glider, &fills, &y0, &grid, &Rk4::new(h).map_err(text)?, sink),
        None => {
            let d = Dop853::new(arg(&a, "rtol")?, arg(&a, "atol")?).map_err(text)?;
            run_with(&glider, &fills, &y0, &grid, &d, sink)
        }
    }
    .map_err(text)?;
    Ok(format!("{rows} {stats:?} {last:?} {bad:?}"))
}

pub fn fisher(t: &str) -> Result<String, String> {
    let Some(Run3 { a, file, y0, fills0, sched, .. }) = run3(t)? else { return Ok(STIFF.into()) };
    let (duration, dt) = (arg(&a, "duration")?, arg(&a, "sample_interval")?);
    if duration > 1000.0 && duration < 1e15 || duration / dt > 1e4 && duration / dt < 1e15 {
        return Ok("skipped: longer than the fuzzing budget".into());
    }
    let noise =
        NoiseModel::new([arg(&a, "noise_omega2")?, arg(&a, "noise_v1")?, arg(&a, "noise_v3")?]).map_err(text)?;
    let exp = Experiment::from_file(&file)
        .map_err(text)?
        .with_noise(noise)
        .with_sample_interval(dt)
        .map_err(text)?
        .with_integrator(Dop853::new(1e-8, 1e-9).map_err(text)?);
    let fim = exp.information(&sched, &y0, fills0, duration).map_err(text)?;
    let crb = fim.crb_sd().map_err(text)?;
    let costs = [AOptimal.cost(&fim), DOptimal.cost(&fim), EOptimal.cost(&fim)];
    let costs: Vec<f64> = costs.into_iter().collect::<Result<_, _>>().map_err(text)?;
    Ok(format!("{crb:?} {costs:?}"))
}

pub fn design(t: &str) -> Result<String, String> {
    let p = parts(t, 2)?;
    let file = VehicleFile::from_toml_str(p[0], "fuzz.toml").map_err(text)?;
    let cfg = DesignConfig::from_toml_str(p[1], "design.toml").map_err(text)?;
    if stiff(&file) {
        return Ok(STIFF.into());
    }
    let g = &cfg.grid;
    let candidates = cfg.decisions_per_stage() as usize;
    let runs = candidates * (1 + (g.stages - 1) * cfg.search.beam_width);
    let small = runs <= 200
        && cfg.search.refine_iterations <= 3
        && cfg.search.polish_sweeps <= 3
        && cfg.search.starts <= 2
        && cfg.bounds.max_stage_s <= 100.0
        && cfg.experiment.sample_interval_s >= 0.5
        && cfg.constraints.monitor_interval_s >= 0.05
        && g.durations_s.iter().all(|d| *d <= 100.0);
    if !small {
        return Ok("skipped: larger than the fuzzing budget".into());
    }
    let (opt, conv) = dp_optimizer::design(&file, &cfg, &|_, _| {}).map_err(text)?;
    // The work is bounded by the sizes, not by the clock: the search evaluates at most its
    // candidate runs (the refinement's iterations, sweeps and starts are bounded above, every
    // run by the step budget).
    assert!(opt.evaluations <= runs, "{} partial designs evaluated, at most {runs} allowed", opt.evaluations);
    Ok(format!("{} {} {:?} {:?}", opt.cost, conv.cost, opt.fim.crb_sd().ok(), conv.fim.crb_sd().ok()))
}

pub fn identify(t: &str) -> Result<String, String> {
    let p = parts(t, 4)?;
    let a = numbers(p[3])?;
    let file = VehicleFile::from_toml_str(p[0], "fuzz.toml").map_err(text)?;
    if stiff(&file) {
        return Ok(STIFF.into());
    }
    let engines = file.require_engines().map_err(text)?;
    let sched = Schedule::from_csv_str(p[1], engines.capacity, "fuzz.csv").map_err(text)?;
    let data = Measurements::from_csv_str(p[2], "meas.csv").map_err(text)?;
    let row = data.initial.ok_or("no t = 0 row")?;
    let (theta, fills0) = (row.theta.ok_or("no theta")?, row.fills.ok_or("no fills")?);
    let y0 = SVector::<f64, 6>::from([0.0, 0.0, theta, row.y[0], row.y[1], row.y[2]]);
    let t_end = data.last_time();
    let problem =
        IdentProblem::new(file.vehicle, file.hydrodynamics, engines, sched, y0, fills0, t_end).map_err(text)?;
    data.check_span(t_end).map_err(text)?;
    let fills = problem.fills().map_err(text)?;
    data.check_fills(|t| fills.fills(t), 1e-6, "the schedule").map_err(text)?;
    let lags = LagWindow::Lags(count(&a, "lags", 0.0, 1e7)?);
    let id = if count(&a, "method", 0.0, 1.0)? == 0 {
        let sg = SavitzkyGolay::new(count(&a, "sg_half_width", 1.0, 1000.0)?, count(&a, "sg_degree", 1.0, 6.0)?)
            .map_err(text)?;
        EquationError { differentiator: sg, lags, ..EquationError::default() }.identify(
            &problem,
            &data,
            &FaerSvd::new(),
        )
    } else {
        let max_iterations = count(&a, "max_iterations", 1.0, 10000.0)?.min(3);
        OutputError { max_iterations, lags, ..OutputError::default() }.identify(&problem, &data, &FaerSvd::new())
    }
    .map_err(text)?;
    Ok(format!("{id:?}"))
}

pub fn hull(t: &str) -> Result<String, String> {
    let a = numbers(t)?;
    let h = Myring::new(
        arg(&a, "a")?,
        arg(&a, "b")?,
        arg(&a, "c")?,
        arg(&a, "d")?,
        arg(&a, "n")?,
        arg(&a, "theta_deg")?.to_radians(),
    )
    .map_err(text)?;
    let flow = match (a.get("speed"), a.get("rho"), a.get("mu"), a.get("y_plus")) {
        (Some(&v), Some(&rho), Some(&mu), Some(&yp)) => Some(FlowConditions::new(v, rho, mu, yp).map_err(text)?),
        _ => None,
    };
    HullReport::new(&h, flow.as_ref()).map(|r| format!("{r:?}")).map_err(text)
}
