//! `glider identify --method output-error`: any sensor set, the initial state as the
//! experiment defines it (known, trim, estimate), the depth offset, a parameter subset and
//! several experiments fitted jointly.
use crate::cmd::identify::args::{Args, StartArg};
use crate::cmd::identify::fit::{Fit, duration, equation_error_method, initial_json, measured_problem};
use crate::common::parse_list;
use crate::observe::parse_parameters;
use anyhow::{Context, Result, bail};
use ballast_actuator::Schedule;
use glider_model::trim::{trim_at_fills, trim_at_glide};
use glider_model::{Output, OutputSet, TwinEngineGlider, VehicleFile};
use lsq_ident::{IdentProblem, LagWindow, LeastSquares, NoiseWeighting, ObservedData, OutputError};
use sensitivity::InitialState;
use serde_json::json;

/// Runs output error on every `--schedule/--data` pair.
pub(crate) fn run<S: LeastSquares>(a: &Args, file: &VehicleFile, outputs: &OutputSet, solver: &S) -> Result<Fit> {
    let engines = file.require_engines()?;
    let params = parse_parameters("--estimate", &a.estimate)?;
    let flag_fills = match &a.initial_fills {
        Some(text) => {
            let v = parse_list("--initial-fills", text)?;
            let [f, af] = v[..] else { bail!("--initial-fills: expected two values F,A [kg]") };
            engines.check_fill("fore", f).context("--initial-fills")?;
            engines.check_fill("aft", af).context("--initial-fills")?;
            Some((f, af))
        }
        None => None,
    };
    let datas: Vec<ObservedData> =
        a.data.iter().map(|d| ObservedData::from_csv_path(d, outputs)).collect::<Result<_, _>>()?;
    // Known when every file carries the whole state at t = 0, trim otherwise: of the fills
    // when they are known, else of the glide of --glide-angle-deg/--speed (its fills then
    // follow the coefficients).
    let fills_known = flag_fills.is_some() || datas.iter().all(|d| d.initial.is_some_and(|i| i.fills.is_some()));
    let mode: InitialState = match a.initial_state {
        Some(m) => m.into(),
        None if datas.iter().all(|d| d.initial.is_some_and(|i| i.full_state().is_some())) => InitialState::Known,
        None => InitialState::Trim,
    };
    let glide = (a.initial.glide_angle_deg.to_radians(), a.initial.speed);
    let trim_glide = (mode == InitialState::Trim && !fills_known).then_some(glide);
    let depth_flag = a.observe.depth()?;
    let depth_is_output = outputs.contains(Output::Depth);
    let depth0_known = depth_flag.is_some() || datas.iter().all(|d| d.initial.is_some_and(|i| i.depth.is_some()));
    let guess = TwinEngineGlider { vehicle: file.vehicle, engines, hydro: file.hydrodynamics };
    let mut experiments = Vec::new();
    let mut initial = Vec::new();
    let mut sources = Vec::new();
    for ((sched_path, data_path), data) in a.schedule.iter().zip(&a.data).zip(datas) {
        let schedule = Schedule::from_csv_path(sched_path, engines.capacity)?;
        let t_end = duration(a, data.last_time(), data_path)?;
        let row = data.initial;
        let shown = data_path.display();
        let row_fills = row.and_then(|r| r.fills);
        if row_fills.is_some() && flag_fills.is_some() {
            bail!("--initial-fills: {shown} has a t = 0 row with the fills, which give the initial fills");
        }
        if row.and_then(|r| r.theta).is_some() && a.initial_theta_deg.is_some() {
            bail!("--initial-theta-deg: {shown} has a t = 0 row with theta, which gives the initial pitch");
        }
        let fills = row_fills.or(flag_fills);
        let (y0, fills0, source) = match (mode, fills) {
            (InitialState::Known, _) => known_start(a, file, &data, fills)?,
            (_, Some(f)) => {
                // The starting point: the steady glide of the fills for the guessed coefficients,
                // with what the t = 0 row or the flags say (estimate: its starting values).
                let mut y = trim_at_fills(&guess, f, &[]).with_context(|| format!("initial state of {shown}"))?.state;
                if let Some(r) = row {
                    for (i, v) in [(2, r.theta), (3, r.omega2), (4, r.v1), (5, r.v3)] {
                        y[i] = v.unwrap_or(y[i]);
                    }
                }
                if let Some(t) = a.initial_theta_deg {
                    y[2] = t.to_radians();
                }
                let source =
                    if row_fills.is_some() { "fills of the data row at t = 0" } else { "fills of --initial-fills" };
                (y, f, source)
            }
            (InitialState::Trim, None) => {
                // Known by its glide: the fills and the attitude follow the coefficients; the
                // guess's glide is only the starting point.
                let t = trim_at_glide(&guess, glide.0, glide.1, &[])
                    .with_context(|| format!("initial state of {shown}: --glide-angle-deg/--speed"))?;
                let mut y = t.state;
                if let Some(th) = row.and_then(|r| r.theta).or(a.initial_theta_deg.map(f64::to_radians)) {
                    bail!(
                        "--initial-state trim: {shown} gives theta = {th} rad at t = 0 but no fills: a trim start known by \
                         --glide-angle-deg/--speed has the pitch of that glide; give the fills (--initial-fills or a \
                         t = 0 row) or use --initial-state estimate"
                    );
                }
                y[1] = 0.0;
                (y, t.fills, "steady glide of --glide-angle-deg/--speed for the current coefficients")
            }
            (_, None) => bail!(
                "--initial-state estimate: the initial fills of {shown} are needed (--initial-fills F,A or fore_fill, \
                 aft_fill columns in a t = 0 row), or use --initial-state trim (the steady glide of \
                 --glide-angle-deg/--speed, its fills following the coefficients)"
            ),
        };
        let mut y0 = y0;
        y0[1] = match (depth_flag, row.and_then(|r| r.depth)) {
            (Some(d), _) | (None, Some(d)) => d,
            // Estimated: start from the first depth sample.
            _ if depth_is_output => data.y[0][outputs.outputs().iter().position(|&o| o == Output::Depth).unwrap_or(0)],
            _ => 0.0,
        };
        let problem = IdentProblem::new(file.vehicle, file.hydrodynamics, engines, schedule, y0, fills0, t_end)
            .with_context(|| format!("identification problem of {shown}"))?;
        // Samples after the end are named as such before the fills are compared.
        data.check_span(t_end).with_context(|| format!("--duration {t_end}"))?;
        if trim_glide.is_none() {
            let fills = problem.fills()?;
            data.check_fills(|t| fills.fills(t), 1e-6, &format!("--schedule {}", sched_path.display()))?;
        }
        sources.push(source);
        experiments.push((problem, data));
    }
    let noise = match &a.noise {
        None => NoiseWeighting::Estimated,
        Some(text) => NoiseWeighting::Sigma(a.observe.sensors(Some(text))?.sigma().to_vec()),
    };
    let lags = a.lags.map_or(LagWindow::Auto, LagWindow::Lags);
    let oe = OutputError {
        parameters: params,
        rtol: a.rtol,
        atol: a.atol,
        max_iterations: a.max_iterations,
        noise: noise.clone(),
        lags,
        initial: mode,
        trim_glide,
        depth0_known,
        ..OutputError::default()
    };
    if a.start == StartArg::EquationError {
        if !outputs.is_report() || experiments.len() > 1 {
            bail!("--start equation-error needs one experiment measuring omega2, v1, v3; use --start params");
        }
        let (p, m, _) = measured_problem(a, file)?;
        let e = equation_error_method(a, lags)?.identify(&p, &m, solver).context("equation-error start")?;
        let h = e.hydro(&experiments[0].0.hydro);
        for (p, _) in &mut experiments {
            *p = p.with_hydro(h);
        }
    }
    let id = oe.identify_observed(&experiments, solver)?;
    // The initial state at the estimate.
    let (mut vehicle, mut hydro) = (file.vehicle, file.hydrodynamics);
    for (n, x) in id.names.iter().zip(&id.estimate) {
        if let Ok(p) = n.parse::<glider_model::Parameter>() {
            *p.slot(&mut vehicle, &mut hydro) = *x;
        }
    }
    let at = TwinEngineGlider { vehicle, engines, hydro };
    let several = experiments.len() > 1;
    for (e, ((p, data), source)) in experiments.iter().zip(&sources).enumerate() {
        let mut y = p.y0;
        let mut fills0 = p.fills0;
        if mode == InitialState::Trim {
            let t = match trim_glide {
                None => trim_at_fills(&at, p.fills0, &[]).context("trim at the estimate")?.state,
                Some((xi, speed)) => {
                    let t = trim_at_glide(&at, xi, speed, &[]).context("trim at the estimate")?;
                    fills0 = t.fills;
                    // The data's fill columns, if any, against the fills of the estimate.
                    let fills = ballast_actuator::FillTrajectory::new(&p.schedule, fills0, p.t_end)?;
                    if let Err(e) = data.check_fills(|t| fills.fills(t), 1e-3, "the fills of the glide at the estimate")
                    {
                        eprintln!("warning: {e}");
                    }
                    t.state
                }
            };
            for i in 2..6 {
                y[i] = t[i];
            }
        }
        for (name, i) in [("depth0", 1), ("omega2_0", 3), ("v1_0", 4), ("v3_0", 5), ("theta_0", 2)] {
            let key = if several { format!("{name}[{}]", e + 1) } else { name.to_string() };
            if let Some(v) = id.get(&key) {
                y[i] = v;
            }
        }
        initial.push(initial_json(source, &y, fills0));
    }
    let sigma = match &noise {
        NoiseWeighting::Sigma(s) => json!(s),
        _ => json!(null),
    };
    Ok(Fit {
        duration: experiments[0].0.t_end,
        source: sources[0].to_string(),
        initial,
        outputs: json!({ "names": outputs.names(), "noise": sigma, "noise_sd": id.noise_sd }),
        initial_state: mode.name(),
        id,
    })
}

/// A known start: the full t = 0 row, else the row and the flags, else the steady glide of
/// `--glide-angle-deg/--speed` with the vehicle file's coefficients (with a warning: held
/// fixed, it biases the estimates when the coefficients are a guess).
fn known_start(
    a: &Args,
    file: &VehicleFile,
    data: &ObservedData,
    fills: Option<(f64, f64)>,
) -> Result<(nalgebra::SVector<f64, 6>, (f64, f64), &'static str)> {
    let row = data.initial;
    if let Some(y) = row.and_then(|r| r.full_state()) {
        return Ok((y, fills.expect("a full row has the fills"), "data row at t = 0"));
    }
    let (glide, glide_fills) = a.initial.solve(file)?;
    let mut y = glide.twin_state();
    let mut missing = Vec::new();
    for (i, name, v) in [
        (2, "theta", row.and_then(|r| r.theta).or(a.initial_theta_deg.map(f64::to_radians))),
        (3, "omega2", row.and_then(|r| r.omega2)),
        (4, "v1", row.and_then(|r| r.v1)),
        (5, "v3", row.and_then(|r| r.v3)),
    ] {
        match v {
            Some(v) => y[i] = v,
            None => missing.push(name),
        }
    }
    let fills = match fills {
        Some(f) => f,
        None => {
            missing.push("fills");
            glide_fills.context("initial fills")?
        }
    };
    if missing.is_empty() {
        return Ok((y, fills, "data row at t = 0 and flags"));
    }
    eprintln!(
        "warning: --initial-state known: {} at t = 0 of {} come from the steady glide of --glide-angle-deg {} \
         --speed {} computed with the vehicle file's coefficients and held fixed; if those coefficients are a \
         guess the estimates are biased: use --initial-state trim (known fills) or estimate",
        missing.join(", "),
        data.source,
        a.initial.glide_angle_deg,
        a.initial.speed
    );
    Ok((y, fills, "steady glide of --glide-angle-deg/--speed with the vehicle file's coefficients"))
}
