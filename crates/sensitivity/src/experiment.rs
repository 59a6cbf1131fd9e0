//! The experiment: vehicle, parameter set, noise, sampling; checkpoints and the start from
//! which the information is accumulated stage by stage.
use crate::initial::{InitialState, InitialUnknown, initial_sensitivity};
use crate::{NoiseModel, SensitivityError, Sensors};
use ballast_actuator::TwinEngines;
use glider_model::integrate::{Dop853, Integrator};
use glider_model::{Output, Parameter, QuadraticHydro, TwinEngineGlider, Vehicle, VehicleFile};
use nalgebra::{DMatrix, SVector};

/// The most columns (parameters and initial-state unknowns) whose sensitivities are
/// propagated at once.
pub const MAX_PARAMETERS: usize = 14;

/// The most samples (and, separately, the most monitoring points) of one propagation: the
/// observation times are held in memory, so a huge duration over a tiny interval is refused
/// before anything is allocated.
pub const MAX_SAMPLES: usize = 10_000_000;

/// A sensitivity experiment on the twin-engine glider, integrated by `I` (by default the
/// eighth-order Dormand-Prince method, whose high order pays at the tight tolerances exact
/// information needs).
#[derive(Debug, Clone)]
pub struct Experiment<I = Dop853> {
    /// Mass properties.
    pub vehicle: Vehicle,
    /// Hydrodynamic coefficients (the nominal values of the K's).
    pub hydro: QuadraticHydro,
    /// The buoyancy engines.
    pub engines: TwinEngines,
    params: Vec<Parameter>,
    sensors: Sensors,
    initial: InitialState,
    trim_glide: Option<(f64, f64)>,
    depth0_known: bool,
    sample_interval: f64,
    monitor_interval: Option<f64>,
    method: SensitivityMethod,
    integrator: I,
}

/// How the sensitivities are propagated. Both are exact (no finite differences); they differ
/// in cost and in reach.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SensitivityMethod {
    /// The variational equations in closed form (`glider_model::tangent`) when every
    /// parameter is a hydrodynamic coefficient, dual numbers otherwise. About twice as fast
    /// as dual numbers for the six K's.
    #[default]
    Auto,
    /// Forward-mode dual numbers through the generic right-hand side, for any parameter set.
    DualNumbers,
}

/// The state of an experiment after a prefix of its schedule: everything needed to evaluate
/// the next stage without re-simulating the prefix.
#[derive(Debug, Clone, PartialEq)]
pub struct Checkpoint {
    /// Time (s).
    pub t: f64,
    /// State `x, z, theta, Omega2, v1, v3`.
    pub state: [f64; 6],
    /// State sensitivities d state / d p (6 x P, P the columns: parameters, then the
    /// initial-state unknowns).
    pub sens: DMatrix<f64>,
    /// Engine fills at `t` (kg).
    pub fills: (f64, f64),
    /// `d fills / d p` at `t` (2 x P: fore, aft): zero unless the initial fills follow the
    /// parameters (a trim start known by its glide angle and speed,
    /// [`Experiment::with_trim_glide`]) and the engine has not yet reached a command.
    pub fill_sens: DMatrix<f64>,
    /// Information accumulated from the samples in `(0, t]` (P x P).
    pub info: DMatrix<f64>,
    /// Number of samples accumulated.
    pub samples: usize,
    /// Largest |alpha| seen so far at the observation times (rad).
    pub max_abs_alpha: f64,
    /// Smallest and largest depth seen so far at the observation times (m).
    pub depth_range: (f64, f64),
}

/// The outputs and their sensitivities at one time.
#[derive(Debug, Clone, PartialEq)]
pub struct SensitivitySample {
    /// Time (s).
    pub t: f64,
    /// State `x, z, theta, Omega2, v1, v3`.
    pub state: [f64; 6],
    /// The outputs of the experiment's sensors at `t`, in their order.
    pub outputs: Vec<f64>,
    /// d outputs / dp (one row per output, one column per parameter or initial-state
    /// unknown; for the default sensors the rows are Omega2, v1, v3).
    pub sens: DMatrix<f64>,
}

impl Experiment<Dop853> {
    /// An experiment on the six K's of the report with the default noise, 1-s samples and the
    /// adaptive Dop853 integrator at rtol 1e-8, atol 1e-9.
    pub fn new(vehicle: Vehicle, hydro: QuadraticHydro, engines: TwinEngines) -> Self {
        Self {
            vehicle,
            hydro,
            engines,
            params: Parameter::SIX.to_vec(),
            sensors: Sensors::default(),
            initial: InitialState::Known,
            trim_glide: None,
            depth0_known: false,
            sample_interval: 1.0,
            monitor_interval: None,
            method: SensitivityMethod::Auto,
            integrator: Dop853::new(1e-8, 1e-9).expect("valid tolerances"),
        }
    }

    /// The experiment for a vehicle file (which must have `[ballast]`).
    pub fn from_file(file: &VehicleFile) -> Result<Self, SensitivityError> {
        Ok(Self::new(file.vehicle, file.hydrodynamics, file.require_engines()?))
    }
}

impl<I: Integrator> Experiment<I> {
    /// Chooses the parameters (1 to 14, no repeats).
    pub fn with_parameters(mut self, params: &[Parameter]) -> Result<Self, SensitivityError> {
        if params.is_empty() || params.len() + self.unknowns().len() > MAX_PARAMETERS {
            return Err(SensitivityError::Invalid {
                field: "parameters",
                value: params.len().to_string(),
                reason: format!("choose between 1 and {MAX_PARAMETERS} parameters"),
            });
        }
        for (i, p) in params.iter().enumerate() {
            if params[..i].contains(p) {
                return Err(SensitivityError::Invalid {
                    field: "parameters",
                    value: p.name().to_string(),
                    reason: "listed twice".into(),
                });
            }
        }
        self.params = params.to_vec();
        Ok(self)
    }

    /// Chooses how the sensitivities are propagated.
    pub fn with_method(mut self, method: SensitivityMethod) -> Self {
        self.method = method;
        self
    }

    /// Whether the propagation uses the closed-form variational equations.
    pub(crate) fn uses_closed_form(&self) -> bool {
        self.method == SensitivityMethod::Auto && self.params.iter().all(|p| p.is_hydrodynamic())
    }

    /// Sets the noise model of the report's outputs `omega2, v1, v3`.
    pub fn with_noise(mut self, noise: NoiseModel) -> Self {
        self.sensors = noise.into();
        self
    }

    /// Sets the sampled outputs and their noise.
    pub fn with_sensors(mut self, sensors: Sensors) -> Result<Self, SensitivityError> {
        self.sensors = sensors;
        self.check_columns()?;
        Ok(self)
    }

    /// Sets how the state at t = 0 is defined ([`InitialState`]).
    pub fn with_initial_state(mut self, initial: InitialState) -> Result<Self, SensitivityError> {
        self.initial = initial;
        self.check_columns()?;
        Ok(self)
    }

    /// For a [`InitialState::Trim`] start: what is known of the steady glide at t = 0 is its
    /// glide-path angle `xi` (rad, negative descending) and speed (m/s), not its fills. The
    /// fills, the attitude and the velocities at t = 0 are then the steady glide of that angle
    /// and speed for the current parameters, with their implicit-function derivatives
    /// ([`glider_model::trim::trim_at_glide`]); the fills passed to [`Experiment::start`]
    /// are replaced, and their derivative is carried along each engine's ramp until it
    /// reaches a command. `None` (the default): the fills are known.
    pub fn with_trim_glide(mut self, glide: Option<(f64, f64)>) -> Result<Self, SensitivityError> {
        if let Some((xi, speed)) = glide
            && !(xi.is_finite() && xi.abs() < std::f64::consts::FRAC_PI_2 && speed.is_finite() && speed > 0.0)
        {
            return Err(SensitivityError::Invalid {
                field: "trim glide",
                value: format!("{} deg, {speed} m/s", xi.to_degrees()),
                reason: "needs a glide-path angle in (-90, 90) deg and a positive speed".into(),
            });
        }
        self.trim_glide = glide;
        Ok(self)
    }

    /// The glide angle (rad) and speed (m/s) of a trim start known by them, if set.
    pub fn trim_glide(&self) -> Option<(f64, f64)> {
        self.trim_glide
    }

    /// Whether the depth at t = 0 (the state z passed as the initial state) is known. When it
    /// is not (the default) and depth is an output, `depth0` is an extra unknown.
    pub fn with_depth0_known(mut self, known: bool) -> Self {
        self.depth0_known = known;
        self
    }

    /// The sensors.
    pub fn sensors(&self) -> &Sensors {
        &self.sensors
    }

    /// How the state at t = 0 is defined.
    pub fn initial_state(&self) -> InitialState {
        self.initial
    }

    /// The initial-state unknowns, after the parameters: `depth0` (depth an output and its
    /// offset not known), then `omega2_0, v1_0, v3_0, theta_0` ([`InitialState::Estimate`]).
    pub fn unknowns(&self) -> Vec<InitialUnknown> {
        let mut u = Vec::new();
        if self.sensors.outputs().contains(Output::Depth) && !self.depth0_known {
            u.push(InitialUnknown::Depth0);
        }
        if self.initial == InitialState::Estimate {
            u.extend(InitialUnknown::ESTIMATE);
        }
        u
    }

    /// The number of sensitivity columns: parameters and initial-state unknowns.
    pub fn columns(&self) -> usize {
        self.params.len() + self.unknowns().len()
    }

    fn check_columns(&self) -> Result<(), SensitivityError> {
        if self.columns() > MAX_PARAMETERS {
            return Err(SensitivityError::Invalid {
                field: "parameters",
                value: format!("{} parameters and {} initial-state unknowns", self.params.len(), self.unknowns().len()),
                reason: format!("at most {MAX_PARAMETERS} columns in all"),
            });
        }
        Ok(())
    }

    /// Samples every `dt` seconds, at t = dt, 2 dt, ... (t = 0 carries no information: S(0) = 0).
    pub fn with_sample_interval(mut self, dt: f64) -> Result<Self, SensitivityError> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(SensitivityError::Invalid {
                field: "sample_interval",
                value: dt.to_string(),
                reason: "must be a positive time in s".into(),
            });
        }
        self.sample_interval = dt;
        Ok(self)
    }

    /// Also observes alpha and depth every `dt` seconds between samples (for constraints).
    pub fn with_monitor_interval(mut self, dt: Option<f64>) -> Result<Self, SensitivityError> {
        if let Some(d) = dt
            && !(d.is_finite() && d > 0.0)
        {
            return Err(SensitivityError::Invalid {
                field: "monitor_interval",
                value: d.to_string(),
                reason: "must be a positive time in s".into(),
            });
        }
        self.monitor_interval = dt;
        Ok(self)
    }

    /// Sets the integrator. The sensitivities are integrated as components of the state
    /// (a flat vector of the 6 states and their 6 P sensitivities), so an adaptive
    /// integrator's error test covers them as it covers the states.
    pub fn with_integrator<J: Integrator>(self, integrator: J) -> Experiment<J> {
        Experiment {
            vehicle: self.vehicle,
            hydro: self.hydro,
            engines: self.engines,
            params: self.params,
            sensors: self.sensors,
            initial: self.initial,
            trim_glide: self.trim_glide,
            depth0_known: self.depth0_known,
            sample_interval: self.sample_interval,
            monitor_interval: self.monitor_interval,
            method: self.method,
            integrator,
        }
    }

    /// The parameters, in order.
    pub fn params(&self) -> &[Parameter] {
        &self.params
    }

    /// The column names, in order: the parameters, then the initial-state unknowns.
    pub fn names(&self) -> Vec<String> {
        let p = self.params.iter().map(|p| p.name().to_string());
        p.chain(self.unknowns().iter().map(|u| u.name().to_string())).collect()
    }

    /// The nominal values of the columns: the parameters' values, then 0 for each
    /// initial-state unknown (so that the A-optimal scale `max(|p|, 1)` of an unknown is 1, in
    /// its own unit: an error of 1 cm in the depth offset weighs the same at any depth).
    pub fn nominal(&self) -> Vec<f64> {
        let p = self.params.iter().map(|p| p.get(&self.vehicle, &self.hydro));
        p.chain(self.unknowns().iter().map(|_| 0.0)).collect()
    }

    /// The sample interval (s).
    pub fn sample_interval(&self) -> f64 {
        self.sample_interval
    }

    pub(crate) fn monitor_interval_value(&self) -> Option<f64> {
        self.monitor_interval
    }

    pub(crate) fn integrator(&self) -> &I {
        &self.integrator
    }

    /// The sample times in `(t0, t_end]`: the multiples `k dt` of the sample interval, rounded
    /// to 1 ns as the output grid's ([`glider_model::simulate::grid_time`]: a decimal interval
    /// gives decimal times). An error when there would be more than [`MAX_SAMPLES`].
    pub fn sample_times(&self, t0: f64, t_end: f64) -> Result<Vec<f64>, SensitivityError> {
        let dt = self.sample_interval;
        let (first, last) = self.sample_indices(t0, t_end);
        let count = last - first + 1.0;
        if !(count <= MAX_SAMPLES as f64) {
            return Err(SensitivityError::Invalid {
                field: "sample_interval",
                value: dt.to_string(),
                reason: format!(
                    "with duration {t_end} s this gives {count} samples in ({t0}, {t_end}] s, more than the limit of {MAX_SAMPLES}: use a sample interval of at least {} s or a shorter duration",
                    (t_end - t0) / MAX_SAMPLES as f64
                ),
            });
        }
        let time = |k: i64| {
            let t = glider_model::simulate::grid_time(k.unsigned_abs() as usize, dt);
            // The rounding may not carry the last sample past the end of the run.
            if k < 0 { -t } else { t.min(t_end) }
        };
        Ok((first as i64..=last as i64).map(time).collect())
    }

    /// The indices `k` of the first and last samples `t = k dt` in `(t0, t_end]`, in floating
    /// point so that they are counted before anything is allocated (`t_end / dt` may be huge).
    fn sample_indices(&self, t0: f64, t_end: f64) -> (f64, f64) {
        let dt = self.sample_interval;
        ((t0 / dt + 1e-9).floor() + 1.0, (t_end / dt + 1e-9).floor())
    }

    /// Checks that a run of `duration` seconds has at least one sample in `(0, duration]`.
    pub fn check_samples(&self, duration: f64) -> Result<(), SensitivityError> {
        // A duration that is not a positive number is left to the fills' own check.
        let (first, last) = self.sample_indices(0.0, duration);
        if duration.is_finite() && duration > 0.0 && last < first {
            return Err(SensitivityError::NoSamples { sample_interval: self.sample_interval, duration });
        }
        Ok(())
    }

    /// The checkpoint at t = 0 with fills `fills0`, zero information and the initial state
    /// as the experiment defines it ([`InitialState`]): `y0` itself (known, estimate: `y0`
    /// is then the point at which the unknowns are evaluated) or, for a trim start, `y0`'s x
    /// and z with the steady glide of `fills0` for the nominal parameters (or, with
    /// [`Experiment::with_trim_glide`], the steady glide of that angle and speed, whose fills
    /// replace `fills0`); `S(0)` accordingly.
    pub fn start(&self, y0: &SVector<f64, 6>, fills0: (f64, f64)) -> Result<Checkpoint, SensitivityError> {
        let p = self.columns();
        let glider = TwinEngineGlider { vehicle: self.vehicle, engines: self.engines, hydro: self.hydro };
        let start =
            initial_sensitivity(self.initial, self.trim_glide, &glider, &self.params, &self.unknowns(), y0, fills0)?;
        let y = start.state;
        Ok(Checkpoint {
            t: 0.0,
            state: y.into(),
            sens: start.sens,
            fills: start.fills,
            fill_sens: start.fill_sens,
            info: DMatrix::zeros(p, p),
            samples: 0,
            max_abs_alpha: y[5].atan2(y[4]).abs(),
            depth_range: (y[1], y[1]),
        })
    }
}
