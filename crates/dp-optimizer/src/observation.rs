//! What a designed experiment observes and estimates.
use glider_model::Parameter;
use sensitivity::{InitialState, Sensors};

/// What the designed experiment observes and estimates: the sensors (default: the
/// configuration's noise on `omega2, v1, v3`), how its initial state is defined and which
/// parameters are estimated (default: the six K's).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Observation {
    /// The sampled outputs and their noise; `None`: `omega2, v1, v3` with `experiment.noise`.
    pub sensors: Option<Sensors>,
    /// How the state at t = 0 is defined (the fills at t = 0 are the design's trim fills; a
    /// trim start is known by the configuration's glide angle and speed, and the fills that
    /// hold it follow the coefficients).
    pub initial: InitialState,
    /// The depth at t = 0 (m) when it is known; otherwise it is 0 and, when depth is an
    /// output, its offset `depth0` is estimated.
    pub initial_depth: Option<f64>,
    /// The estimated parameters; `None`: the six K's.
    pub parameters: Option<Vec<Parameter>>,
}
