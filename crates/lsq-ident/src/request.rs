//! An identification as its user asks for it (`glider identify`, the Python `identify`): the
//! experiments' files, the method and its settings, the sensors and their noise, the estimated
//! parameters and the start ([`InitialRequest`]), run to an [`IdentifyReport`] and the vehicle
//! file with the estimates in place. The front ends only map their flags or keywords onto an
//! [`IdentifyRequest`].
use crate::report::{FittedOutputs, IdentifyReport, InitialReport};
use crate::start::{InitialRequest, StartSource};
use crate::{
    EquationError, IdentError, IdentProblem, Identification, LagWindow, LeastSquares, Measurements, NoiseWeighting,
    ObservedData, OutputError,
};
use ballast_actuator::{FillTrajectory, Schedule, TwinEngines};
use glider_model::trim::{trim_at_fills, trim_at_glide};
use glider_model::{OutputSet, Parameter, TwinEngineGlider, VehicleFile};
use sensitivity::{InitialState, Sensors};
use std::path::PathBuf;

/// Where a schedule or a data file comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum Source {
    /// A file.
    Path(PathBuf),
    /// CSV text and the name messages give it.
    Text {
        /// The CSV text.
        text: String,
        /// Its name in messages.
        name: String,
    },
    /// A schedule already read and validated (with any capacity): its commands are checked
    /// against the engines' capacity when it is used (schedules only).
    Stages {
        /// The schedule.
        schedule: Schedule,
        /// Its name in messages.
        name: String,
    },
    /// Named columns of numbers (data only; row k stands for line k + 2 in messages).
    Columns {
        /// The columns: name and values, all of one length.
        columns: Vec<(String, Vec<f64>)>,
        /// Their name in messages.
        name: String,
    },
}

impl Source {
    /// The name messages give it.
    pub fn name(&self) -> String {
        match self {
            Self::Path(p) => p.display().to_string(),
            Self::Text { name, .. } | Self::Stages { name, .. } | Self::Columns { name, .. } => name.clone(),
        }
    }

    /// The columns as names and slices.
    fn slices(columns: &[(String, Vec<f64>)]) -> Vec<(&str, &[f64])> {
        columns.iter().map(|(n, c)| (n.as_str(), c.as_slice())).collect()
    }

    fn schedule(&self, capacity: f64) -> Result<Schedule, IdentError> {
        Ok(match self {
            Self::Path(p) => Schedule::from_csv_path(p, capacity)?,
            Self::Text { text, name } => Schedule::from_csv_str(text, capacity, name)?,
            Self::Stages { schedule, name } => Schedule::new(schedule.stages().to_vec(), capacity, name)?,
            Self::Columns { name, .. } => {
                return Err(IdentError::Request(format!("{name}: a schedule is read from a file, CSV text or stages")));
            }
        })
    }

    fn observed(&self, outputs: &OutputSet) -> Result<ObservedData, IdentError> {
        match self {
            Self::Path(p) => ObservedData::from_csv_path(p, outputs),
            Self::Text { text, name } => ObservedData::from_csv_str(text, name, outputs),
            Self::Columns { columns, name } => ObservedData::from_columns(&Self::slices(columns), name, outputs),
            Self::Stages { name, .. } => {
                Err(IdentError::Request(format!("{name}: data are read from a file, CSV text or columns")))
            }
        }
    }

    fn measurements(&self) -> Result<Measurements, IdentError> {
        match self {
            Self::Path(p) => Measurements::from_csv_path(p),
            Self::Text { text, name } => Measurements::from_csv_str(text, name),
            Self::Columns { columns, name } => Measurements::from_columns(&Self::slices(columns), name),
            Self::Stages { name, .. } => {
                Err(IdentError::Request(format!("{name}: data are read from a file, CSV text or columns")))
            }
        }
    }
}

/// One experiment: its input schedule and its measurements.
#[derive(Debug, Clone, PartialEq)]
pub struct ExperimentInput {
    /// The schedule (CSV: t_start_s, fore_cmd_kg, aft_cmd_kg, max_rate_kg_per_s).
    pub schedule: Source,
    /// The measurements (CSV: t and one column per output).
    pub data: Source,
}

/// The identification method.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MethodChoice {
    /// The report's equation error from Omega2, v1, v3.
    EquationError,
    /// Output error (maximum likelihood), any sensors, several experiments.
    OutputError,
}

/// Where output error starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum StartFrom {
    /// The vehicle file's coefficients.
    #[default]
    Params,
    /// The equation-error estimate from the same data.
    EquationError,
}

/// An identification as the user asks for it.
#[derive(Debug, Clone, PartialEq)]
pub struct IdentifyRequest {
    /// The method.
    pub method: MethodChoice,
    /// The experiments (equation error: exactly one).
    pub experiments: Vec<ExperimentInput>,
    /// The measured outputs.
    pub outputs: OutputSet,
    /// Fixed noise standard deviations, one per output; `None`: estimated (output error).
    pub noise: Option<Vec<f64>>,
    /// The estimated parameters (equation error: the six K's).
    pub estimate: Vec<Parameter>,
    /// The state at t = 0.
    pub initial: InitialRequest,
    /// The duration (s); `None`: each experiment's last sample time.
    pub duration: Option<f64>,
    /// Where output error starts.
    pub start: StartFrom,
    /// Output error's integration tolerances and iteration budget.
    pub rtol: f64,
    /// See `rtol`.
    pub atol: f64,
    /// See `rtol`.
    pub max_iterations: usize,
    /// Equation error's differentiator and pitch source (its `lags` is `lags`).
    pub equation_error: EquationError,
    /// Lags of the colored-residual correction.
    pub lags: LagWindow,
}

impl IdentifyRequest {
    /// Output error of the experiments with the defaults of `glider identify`: the report's
    /// outputs with estimated noise, the six K's, the default start, rtol 1e-10, atol 1e-12,
    /// 50 iterations, automatic lags.
    pub fn new(method: MethodChoice, experiments: Vec<ExperimentInput>) -> Self {
        Self {
            method,
            experiments,
            outputs: OutputSet::default(),
            noise: None,
            estimate: Parameter::SIX.to_vec(),
            initial: InitialRequest::default(),
            duration: None,
            start: StartFrom::Params,
            rtol: 1e-10,
            atol: 1e-12,
            max_iterations: 50,
            equation_error: EquationError::default(),
            lags: LagWindow::Auto,
        }
    }
}

/// What an identification gives: the report, the vehicle file with the estimates in place
/// (the colored-residual standard errors beside them) and where the first start came from.
#[derive(Debug, Clone, PartialEq)]
pub struct Identified {
    /// The report.
    pub report: IdentifyReport,
    /// The vehicle file with the estimates.
    pub fitted: VehicleFile,
    /// Where the first experiment's start came from.
    pub source: StartSource,
}

impl IdentifyRequest {
    /// Runs the identification on the vehicle `file` (its coefficients are the guess) with
    /// `solver`; `warn` receives each warning as it arises (a start held fixed at a guess, a
    /// fit that did not converge, a negative drag).
    pub fn run<S: LeastSquares>(
        &self,
        file: &VehicleFile,
        solver: &S,
        warn: &mut dyn FnMut(String),
    ) -> Result<Identified, IdentError> {
        self.check_distinct_data()?;
        let (id, outputs, duration, state, starts) = match self.method {
            MethodChoice::EquationError => self.equation_error(file, solver)?,
            MethodChoice::OutputError => self.output_error(file, solver, warn)?,
        };
        if !id.converged {
            warn(format!("output error did not converge in {} iterations", id.iterations));
        }
        for (name, k) in id.names.iter().zip(&id.estimate) {
            if (name == "k_d0" || name == "k_d") && *k < 0.0 {
                warn(format!(
                    "{name} = {k:.6} < 0 is a negative drag: check that the data, the schedule and the vehicle file \
                     belong together"
                ));
            }
        }
        let source = starts[0].0;
        let experiments = starts.iter().map(|(s, y, f)| InitialReport::new(s.describe(), y, *f)).collect();
        let mut fitted = with_estimates(file, &id);
        // The standard errors go with the estimates (the colored-residual ones, which hold for
        // correlated residuals), so that a redesign at the estimate can use them as a prior.
        let se = id.names.iter().zip(&id.std_error_corrected).filter(|(n, _)| n.parse::<Parameter>().is_ok());
        fitted.std_error = Some(se.map(|(n, s)| (n.clone(), *s)).collect());
        let report = IdentifyReport::new(id, outputs, duration, state.name(), experiments);
        if let Some((name, v)) = report.first_not_finite() {
            return Err(IdentError::Request(format!(
                "{}: {name} = {v}: the result is not finite (the data or the settings leave the range of a double)",
                report.identification.method
            )));
        }
        Ok(Identified { report, fitted, source })
    }

    /// Refuses the same data in two experiments (a path twice, a link to the same file, equal
    /// text or equal columns): its samples would be fitted twice and every standard error
    /// understated by sqrt(2).
    fn check_distinct_data(&self) -> Result<(), IdentError> {
        let files: Vec<Option<PathBuf>> = self
            .experiments
            .iter()
            .map(|e| match &e.data {
                Source::Path(p) => std::fs::canonicalize(p).ok(),
                _ => None,
            })
            .collect();
        for j in 0..self.experiments.len() {
            for i in 0..j {
                let (a, b) = (&self.experiments[i].data, &self.experiments[j].data);
                let same = match (a, b) {
                    (Source::Path(_), Source::Path(_)) => files[i].is_some() && files[i] == files[j],
                    (Source::Text { text: x, .. }, Source::Text { text: y, .. }) => x == y,
                    (Source::Columns { columns: x, .. }, Source::Columns { columns: y, .. }) => x == y,
                    _ => false,
                };
                if same {
                    let how = if matches!(a, Source::Path(_)) { "are one file" } else { "hold the same samples" };
                    return Err(IdentError::Request(format!(
                        "experiments {} and {} have the same data ({} and {} {how}): its samples would be fitted \
                         twice and the standard errors understated; give each measurement file once",
                        i + 1,
                        j + 1,
                        a.name(),
                        b.name()
                    )));
                }
            }
        }
        Ok(())
    }

    /// The duration of an experiment whose data end at `last`: the request's, checked, or `last`.
    fn duration_of(&self, last: f64, data: &Source) -> Result<f64, IdentError> {
        Ok(match self.duration {
            Some(t) if !(t.is_finite() && t > 0.0) => {
                return Err(IdentError::Request(format!(
                    "--duration {}: must be a positive time in s",
                    ballast_actuator::show_number(t)
                )));
            }
            Some(t) if t > last * (1.0 + 1e-12) => {
                return Err(IdentError::Request(format!(
                    "--duration {t} s runs past the data ({} ends at t = {last} s): what the input does after {last} \
                     s would not be identified from; give --duration {last} or data that cover the run",
                    data.name()
                )));
            }
            Some(t) => t,
            None => last,
        })
    }

    fn equation_error_method(&self) -> EquationError {
        EquationError { lags: self.lags, ..self.equation_error }
    }

    /// The problem of equation error, or of an equation-error start, on the first experiment,
    /// and where its start came from.
    fn measured_problem(
        &self,
        file: &VehicleFile,
        engines: TwinEngines,
    ) -> Result<(IdentProblem, Measurements, StartSource), IdentError> {
        let e = &self.experiments[0];
        let schedule = e.schedule.schedule(engines.capacity)?;
        let data = e.data.measurements()?;
        let t_end = self.duration_of(data.last_time(), &e.data)?;
        if self.equation_error.theta == crate::ThetaSource::Measured && data.theta.is_none() {
            return Err(IdentError::Request(format!("--theta measured: {} has no theta column", e.data.name())));
        }
        let guess = TwinEngineGlider { vehicle: file.vehicle, engines, hydro: file.hydrodynamics };
        let known = self.initial.known(&guess, &ObservedData::from(&data))?;
        let (y0, fills0) = (known.y0, known.fills);
        let source = match (known.full_row, self.initial.theta_deg.is_some() || self.initial.fills.is_some()) {
            (true, _) => StartSource::DataRow,
            (false, true) => StartSource::FlagsAndGlide,
            (false, false) => StartSource::KnownGlide,
        };
        let problem = IdentProblem::new(file.vehicle, file.hydrodynamics, engines, schedule, y0, fills0, t_end)
            .map_err(|e| IdentError::within("identification problem", e))?;
        // Samples after the end are named as such before the fills are compared (a shorter
        // duration would otherwise read as data from another input).
        data.check_span(t_end).map_err(|e| IdentError::within(&format!("--duration {t_end}"), e))?;
        // Data written by `glider simulate` carry the fills: they must be the schedule's.
        let fills = problem.fills()?;
        data.check_fills(|t| fills.fills(t), 1e-6, &format!("--schedule {}", e.schedule.name()))?;
        Ok((problem, data, source))
    }
}

/// What a method returns: the identification, the outputs, the duration, the kind of start
/// and, per experiment, where its start came from, the state and the fills at the estimate.
type MethodResult =
    (Identification, FittedOutputs, f64, InitialState, Vec<(StartSource, nalgebra::SVector<f64, 6>, (f64, f64))>);

impl IdentifyRequest {
    fn equation_error<S: LeastSquares>(&self, file: &VehicleFile, solver: &S) -> Result<MethodResult, IdentError> {
        if !self.outputs.is_report() {
            return Err(IdentError::Request(format!(
                "--method equation-error solves the dynamics for the forces from omega2, v1, v3 and their derivatives, \
                 so it cannot use --outputs {}: use --method output-error, which fits the simulated outputs to any \
                 sensor set",
                self.outputs
            )));
        }
        if self.experiments.len() != 1 {
            return Err(IdentError::Request(
                "--method equation-error fits one experiment: use --method output-error for several".into(),
            ));
        }
        if self.initial.state.is_some_and(|m| m != InitialState::Known) || self.initial.depth.is_some() {
            return Err(IdentError::Request(
                "--initial-state trim/estimate and --initial-depth are options of --method output-error".into(),
            ));
        }
        if self.estimate != Parameter::SIX {
            return Err(IdentError::Request(
                "--estimate: equation error estimates the six K's; use --method output-error for a subset".into(),
            ));
        }
        let engines = file.require_engines()?;
        self.initial.check(&engines)?;
        let (problem, data, source) = self.measured_problem(file, engines)?;
        let id = self.equation_error_method().identify(&problem, &data, solver)?;
        let outputs = FittedOutputs { names: self.outputs.names(), noise: None, noise_sd: None };
        Ok((id, outputs, problem.t_end, InitialState::Known, vec![(source, problem.y0, problem.fills0)]))
    }

    fn output_error<S: LeastSquares>(
        &self,
        file: &VehicleFile,
        solver: &S,
        warn: &mut dyn FnMut(String),
    ) -> Result<MethodResult, IdentError> {
        let engines = file.require_engines()?;
        self.initial.check(&engines)?;
        let datas: Vec<ObservedData> =
            self.experiments.iter().map(|e| e.data.observed(&self.outputs)).collect::<Result<_, _>>()?;
        let state = self.initial.state_for(&datas);
        let guess = TwinEngineGlider { vehicle: file.vehicle, engines, hydro: file.hydrodynamics };
        let mut experiments = Vec::new();
        let mut starts = Vec::new();
        for (e, data) in self.experiments.iter().zip(datas) {
            let schedule = e.schedule.schedule(engines.capacity)?;
            let t_end = self.duration_of(data.last_time(), &e.data)?;
            let start = self.initial.resolve(state, &guess, &data)?;
            if let Some(w) = &start.warning {
                warn(w.clone());
            }
            let problem =
                IdentProblem::new(file.vehicle, file.hydrodynamics, engines, schedule, start.y0, start.fills, t_end)
                    .map_err(|err| IdentError::within(&format!("identification problem of {}", e.data.name()), err))?;
            // Samples after the end are named as such before the fills are compared.
            data.check_span(t_end).map_err(|err| IdentError::within(&format!("--duration {t_end}"), err))?;
            if start.condition.trim_glide().is_none() {
                let fills = problem.fills()?;
                data.check_fills(|t| fills.fills(t), 1e-6, &format!("--schedule {}", e.schedule.name()))?;
            }
            starts.push(start);
            experiments.push((problem, data));
        }
        // One kind of trim for all: known fills everywhere, or the glide everywhere.
        let trim_glide = starts[0].condition.trim_glide();
        if let Some(s) = starts.iter().position(|s| s.condition.trim_glide() != trim_glide) {
            let (with, without) = if trim_glide.is_some() { (s, 0) } else { (0, s) };
            return Err(IdentError::Request(format!(
                "--initial-state trim: {} gives the initial fills and {} does not: a joint fit starts every \
                 experiment from its known fills or every one from the glide of --glide-angle-deg/--speed; give \
                 --initial-fills or the fills in a t = 0 row of every file",
                self.experiments[with].data.name(),
                self.experiments[without].data.name()
            )));
        }
        let noise = match &self.noise {
            None => NoiseWeighting::Estimated,
            Some(sigma) => NoiseWeighting::Sigma(
                Sensors::new(self.outputs.clone(), sigma)
                    .map_err(|e| IdentError::within("--noise", e.into()))?
                    .sigma()
                    .to_vec(),
            ),
        };
        let depth0_known = self.initial.depth.is_some()
            || experiments.iter().all(|(_, d)| d.initial.is_some_and(|i| i.depth.is_some()));
        let oe = OutputError {
            parameters: self.estimate.clone(),
            rtol: self.rtol,
            atol: self.atol,
            max_iterations: self.max_iterations,
            noise: noise.clone(),
            lags: self.lags,
            initial: state,
            trim_glide,
            depth0_known,
            ..OutputError::default()
        };
        if self.start == StartFrom::EquationError {
            if !self.outputs.is_report() || experiments.len() > 1 {
                return Err(IdentError::Request(
                    "--start equation-error needs one experiment measuring omega2, v1, v3; use --start params".into(),
                ));
            }
            let (p, m, _) = self.measured_problem(file, engines)?;
            let e = self
                .equation_error_method()
                .identify(&p, &m, solver)
                .map_err(|e| IdentError::within("equation-error start", e))?;
            let h = e.hydro(&experiments[0].0.hydro);
            for (p, _) in &mut experiments {
                *p = p.with_hydro(h);
            }
        }
        let id = oe.identify_observed(&experiments, solver)?;
        let at = {
            let f = with_estimates(file, &id);
            TwinEngineGlider { vehicle: f.vehicle, engines, hydro: f.hydrodynamics }
        };
        let several = experiments.len() > 1;
        let mut initial = Vec::new();
        for (e, ((p, data), start)) in experiments.iter().zip(&starts).enumerate() {
            let mut y = p.y0;
            let mut fills0 = p.fills0;
            if state == InitialState::Trim {
                let t = match trim_glide {
                    None => {
                        trim_at_fills(&at, p.fills0, &[])
                            .map_err(|e| IdentError::within("trim at the estimate", e.into()))?
                            .state
                    }
                    Some((xi, speed)) => {
                        let t = trim_at_glide(&at, xi, speed, &[])
                            .map_err(|e| IdentError::within("trim at the estimate", e.into()))?;
                        fills0 = t.fills;
                        // The data's fill columns, if any, against the fills of the estimate.
                        let fills = FillTrajectory::new(&p.schedule, fills0, p.t_end)?;
                        if let Err(e) =
                            data.check_fills(|t| fills.fills(t), 1e-3, "the fills of the glide at the estimate")
                        {
                            warn(e.to_string());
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
            initial.push((start.source, y, fills0));
        }
        let sigma = match &noise {
            NoiseWeighting::Sigma(s) => Some(s.clone()),
            _ => None,
        };
        let outputs = FittedOutputs { names: self.outputs.names(), noise: sigma, noise_sd: Some(id.noise_sd.clone()) };
        Ok((id, outputs, experiments[0].0.t_end, state, initial))
    }
}

/// The vehicle file with the estimated parameters in place (the initial-state unknowns are
/// not parameters of the file).
fn with_estimates(file: &VehicleFile, id: &Identification) -> VehicleFile {
    let mut fitted = file.clone();
    for (n, x) in id.names.iter().zip(&id.estimate) {
        if let Ok(p) = n.parse::<Parameter>() {
            *p.slot(&mut fitted.vehicle, &mut fitted.hydrodynamics) = *x;
        }
    }
    fitted
}
