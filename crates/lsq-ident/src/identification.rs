//! The identification problem (vehicle, engines, schedule, known initial state and fills) and
//! its result, shared by the equation-error and output-error methods (the crate README, "Identification").
use crate::IdentError;
use ballast_actuator::{FillTrajectory, Schedule, TwinEngines};
use glider_model::integrate::Dop853;
use glider_model::{QuadraticHydro, TwinEngineGlider, Vehicle};
use nalgebra::SVector;
use serde::Serialize;

/// An identification experiment: everything but the measurements. The initial state `y0` and
/// fills `fills0` at t = 0 are known inputs (not functions of the coefficients: S(0) = 0).
#[derive(Debug, Clone, PartialEq)]
pub struct IdentProblem {
    /// Mass properties (known).
    pub vehicle: Vehicle,
    /// Hydrodynamic coefficients: the starting guess of output error, and the known K_Omega2
    /// of equation error.
    pub hydro: QuadraticHydro,
    /// The buoyancy engines.
    pub engines: TwinEngines,
    /// The input schedule.
    pub schedule: Schedule,
    /// State `x, z, theta, Omega2, v1, v3` at t = 0.
    pub y0: SVector<f64, 6>,
    /// Fore and aft fills at t = 0 (kg).
    pub fills0: (f64, f64),
    /// End of the experiment (s).
    pub t_end: f64,
}

impl IdentProblem {
    /// Checks the duration and the initial fills.
    pub fn new(
        vehicle: Vehicle,
        hydro: QuadraticHydro,
        engines: TwinEngines,
        schedule: Schedule,
        y0: SVector<f64, 6>,
        fills0: (f64, f64),
        t_end: f64,
    ) -> Result<Self, IdentError> {
        let p = Self { vehicle, hydro, engines, schedule, y0, fills0, t_end };
        p.fills()?;
        if y0.iter().any(|v| !v.is_finite()) || y0[4].hypot(y0[5]) == 0.0 {
            return Err(IdentError::Invalid {
                field: "initial state",
                value: format!("{:?}", y0.as_slice()),
                reason: "must be finite with a nonzero speed".into(),
            });
        }
        Ok(p)
    }

    /// The exact fills of the schedule from `fills0` over `[0, t_end]`.
    pub fn fills(&self) -> Result<FillTrajectory, IdentError> {
        Ok(FillTrajectory::new(&self.schedule, self.fills0, self.t_end)?)
    }

    /// The same problem with other hydrodynamic coefficients (e.g. a new starting guess).
    pub fn with_hydro(&self, hydro: QuadraticHydro) -> Self {
        Self { hydro, ..self.clone() }
    }

    /// Simulates the outputs `(Omega2, v1, v3)` and the pitch theta at `times` (sorted, in
    /// `[0, t_end]`) with coefficients `hydro`, by Dop853 at the given tolerances.
    pub fn simulate(
        &self,
        hydro: &QuadraticHydro,
        times: &[f64],
        rtol: f64,
        atol: f64,
    ) -> Result<(Vec<[f64; 3]>, Vec<f64>), IdentError> {
        let glider = TwinEngineGlider { vehicle: self.vehicle, engines: self.engines, hydro: *hydro };
        let integ = Dop853::new(rtol, atol)?;
        let (samples, _) = glider_model::simulate::run(&glider, &self.fills()?, &self.y0, times, &integ)?;
        Ok((
            samples.iter().map(|s| [s.state[3], s.state[4], s.state[5]]).collect(),
            samples.iter().map(|s| s.state[2]).collect(),
        ))
    }
}

/// The result of one identification.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Identification {
    /// `equation-error` or `output-error`.
    pub method: &'static str,
    /// Parameter names, in the order of the other vectors (`parameters` in the reports).
    #[serde(rename = "parameters")]
    pub names: Vec<String>,
    /// The estimates.
    pub estimate: Vec<f64>,
    /// Conventional standard errors (white residuals).
    pub std_error: Vec<f64>,
    /// Standard errors corrected for colored residuals (see [`crate::LagWindow`]).
    pub std_error_corrected: Vec<f64>,
    /// What the residuals are: the outputs `omega2, v1, v3` (output error) or the equations
    /// `lift, drag, moment` (equation error).
    pub residual_names: Vec<String>,
    /// RMS of the residuals, per entry of `residual_names` [rad/s, m/s, m/s] or [N, N, N m].
    pub residual_rms: Vec<f64>,
    /// Estimated noise standard deviations, per entry of `residual_names` (output error: the
    /// maximum-likelihood `sqrt(R_jj)`; equation error: `s_j = |r_j| / sqrt(N - 2)`).
    pub noise_sd: Vec<f64>,
    /// Number of samples used.
    pub samples: usize,
    /// Gauss-Newton iterations (1 for the linear equation-error solve).
    pub iterations: usize,
    /// Whether the convergence criteria were met.
    pub converged: bool,
    /// Final cost: output error `1/2 sum_i v_i^T R^-1 v_i`, equation error `1/2 |r|^2` summed
    /// over the three equations.
    pub cost: f64,
    /// Lags summed by the colored-residual correction.
    pub lags: usize,
}

impl Identification {
    /// The estimate of a parameter by name.
    pub fn get(&self, name: &str) -> Option<f64> {
        self.names.iter().position(|n| n == name).map(|i| self.estimate[i])
    }

    /// `base` with the estimated hydrodynamic coefficients in place.
    pub fn hydro(&self, base: &QuadraticHydro) -> QuadraticHydro {
        let mut v = Vehicle::report();
        let mut h = *base;
        for (n, x) in self.names.iter().zip(&self.estimate) {
            if let Ok(p) = n.parse::<glider_model::Parameter>()
                && p.is_hydrodynamic()
            {
                *p.slot(&mut v, &mut h) = *x;
            }
        }
        h
    }
}
