//! One description of an experiment: what it measures and with what noise, which parameters
//! it estimates, how often it samples, and how its state at t = 0 is defined
//! ([`InitialCondition`], each kind with the data that define it). `glider identify`,
//! `fisher`, `design` and the Python functions map their options onto it; `lsq-ident`'s
//! `resolve_initial` turns what a data file and the options say into an [`InitialCondition`].
use crate::{Experiment, InitialState, SensitivityError, Sensors};
use glider_model::Parameter;
use glider_model::integrate::Integrator;
use nalgebra::SVector;

/// How the state at t = 0 is defined, with what defines it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum InitialCondition {
    /// The state `x, z, theta, Omega2, v1, v3` and the fills (kg) at t = 0 are given and depend
    /// on no parameter.
    Known {
        /// The state at t = 0.
        y0: SVector<f64, 6>,
        /// Fore and aft fills at t = 0 (kg).
        fills: (f64, f64),
    },
    /// The glider starts in the steady glide that these fills hold for the current
    /// coefficients (its attitude and speed follow the coefficients).
    TrimAtFills {
        /// Fore and aft fills at t = 0 (kg).
        fills: (f64, f64),
    },
    /// The glider starts in the steady glide of this angle and speed for the current
    /// coefficients: the fills, attitude and velocities at t = 0 all follow the coefficients.
    TrimAtGlide {
        /// Glide-path angle (rad, negative descending).
        xi: f64,
        /// Speed through the water (m/s).
        speed: f64,
    },
    /// Omega2, v1, v3 and theta at t = 0 are extra unknowns, started from `y0`; the fills are
    /// known.
    Estimate {
        /// The starting values of the state at t = 0.
        y0: SVector<f64, 6>,
        /// Fore and aft fills at t = 0 (kg).
        fills: (f64, f64),
    },
}

impl InitialCondition {
    /// The kind: known, trim or estimate.
    pub fn state(&self) -> InitialState {
        match self {
            Self::Known { .. } => InitialState::Known,
            Self::TrimAtFills { .. } | Self::TrimAtGlide { .. } => InitialState::Trim,
            Self::Estimate { .. } => InitialState::Estimate,
        }
    }

    /// The glide angle (rad) and speed (m/s) of a trim start known by them.
    pub fn trim_glide(&self) -> Option<(f64, f64)> {
        match *self {
            Self::TrimAtGlide { xi, speed } => Some((xi, speed)),
            _ => None,
        }
    }

    /// The fills at t = 0 when they are known (every kind but [`InitialCondition::TrimAtGlide`]).
    pub fn fills(&self) -> Option<(f64, f64)> {
        match *self {
            Self::Known { fills, .. } | Self::TrimAtFills { fills } | Self::Estimate { fills, .. } => Some(fills),
            Self::TrimAtGlide { .. } => None,
        }
    }
}

/// An experiment as its user describes it: the sensors with their noise, the estimated
/// parameters, the sample interval, the depth at t = 0 when it is known, and the initial
/// condition.
#[derive(Debug, Clone, PartialEq)]
pub struct ExperimentSpec {
    /// The sampled outputs and their noise.
    pub sensors: Sensors,
    /// The estimated parameters.
    pub parameters: Vec<Parameter>,
    /// The interval between samples (s); `None` when the samples are a data file's.
    pub sample_interval: Option<f64>,
    /// The depth at t = 0 (m) when it is known; otherwise, with depth an output, its offset
    /// `depth0` is an extra unknown.
    pub initial_depth: Option<f64>,
    /// How the state at t = 0 is defined.
    pub initial: InitialCondition,
}

impl<I: Integrator> Experiment<I> {
    /// The experiment `spec` describes: its sensors, parameters, sample interval (when it has
    /// one), initial state and whether the depth at t = 0 is known.
    pub fn with_spec(self, spec: &ExperimentSpec) -> Result<Self, SensitivityError> {
        let e = self
            .with_parameters(&spec.parameters)?
            .with_sensors(spec.sensors.clone())?
            .with_initial_state(spec.initial.state())?
            .with_trim_glide(spec.initial.trim_glide())?
            .with_depth0_known(spec.initial_depth.is_some());
        match spec.sample_interval {
            Some(dt) => e.with_sample_interval(dt),
            None => Ok(e),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_spec_sets_what_the_builders_set() {
        let file = glider_model::VehicleFile::report();
        let sensors = Sensors::new("theta,depth,speed".parse().unwrap(), &[2e-3, 0.02, 0.01]).unwrap();
        let spec = ExperimentSpec {
            sensors: sensors.clone(),
            parameters: vec![Parameter::KD0, Parameter::KL],
            sample_interval: Some(2.0),
            initial_depth: None,
            initial: InitialCondition::TrimAtGlide { xi: -0.5, speed: 0.4 },
        };
        let e = Experiment::from_file(&file).unwrap().with_spec(&spec).unwrap();
        assert_eq!(e.sensors(), &sensors);
        assert_eq!(e.initial_state(), InitialState::Trim);
        assert_eq!(e.trim_glide(), Some((-0.5, 0.4)));
        // Depth is an output and its offset unknown: depth0 is a column after the two parameters.
        assert_eq!(e.columns(), 3);
        let known = ExperimentSpec { initial_depth: Some(0.0), ..spec };
        assert_eq!(Experiment::from_file(&file).unwrap().with_spec(&known).unwrap().columns(), 2);
        assert_eq!(known.initial.fills(), None);
    }
}
