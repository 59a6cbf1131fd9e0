//! What both methods of `glider identify` share: the fit they return, the initial state of the
//! data and the equation-error problem (the method itself, and the start of output error).
use crate::cmd::identify::args::{Args, ThetaArg};
use crate::common::parse_list;
use anyhow::{Context, Result, bail};
use ballast_actuator::Schedule;
use lsq_ident::{EquationError, IdentProblem, Identification, LagWindow, Measurements, SavitzkyGolay, ThetaSource};
use nalgebra::SVector;
use serde_json::json;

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
