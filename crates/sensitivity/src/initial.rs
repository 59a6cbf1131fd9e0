//! The initial state as the experiment defines it, and its sensitivity `S(0) = d state(0)/dp`
//! (docs/model.md, "The initial state").
//!
//! * [`InitialState::Known`]: the state at t = 0 is given and depends on no parameter,
//!   `S(0) = 0`.
//! * [`InitialState::Trim`]: the glider starts in the steady glide that its known fills hold
//!   for the current parameters (`glider_model::trim`): theta, v1, v3 at t = 0 follow the
//!   coefficients, `S(0)` is their implicit-function derivative.
//! * [`InitialState::Estimate`]: `Omega2, v1, v3, theta` at t = 0 are extra unknowns
//!   (`omega2_0, v1_0, v3_0, theta_0`), each with a unit column of `S(0)`.
//!
//! When depth is an output, its offset `depth0 = z(0)` is an extra unknown unless it is given
//! (a unit column on z: z enters no other equation).
use crate::SensitivityError;
use glider_model::trim::trim_at_fills;
use glider_model::{Parameter, QuadraticHydro, TwinEngineGlider};
use nalgebra::{DMatrix, SVector};

/// How the state at t = 0 is defined.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum InitialState {
    /// Given, independent of the parameters.
    #[default]
    Known,
    /// The steady glide of the known initial fills for the current parameters.
    Trim,
    /// Omega2, v1, v3 and theta at t = 0 estimated as extra unknowns.
    Estimate,
}

impl InitialState {
    /// The command-line name: `known`, `trim` or `estimate`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Known => "known",
            Self::Trim => "trim",
            Self::Estimate => "estimate",
        }
    }
}

/// An extra unknown of the initial state: a unit column of `S(0)` on one state.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InitialUnknown {
    /// The depth at t = 0 (m): state z.
    Depth0,
    /// Omega2 at t = 0 (rad/s).
    Omega20,
    /// v1 at t = 0 (m/s).
    V10,
    /// v3 at t = 0 (m/s).
    V30,
    /// theta at t = 0 (rad).
    Theta0,
}

impl InitialUnknown {
    /// The four unknowns of [`InitialState::Estimate`], in their order.
    pub const ESTIMATE: [InitialUnknown; 4] = [Self::Omega20, Self::V10, Self::V30, Self::Theta0];

    /// The name in reports: `depth0`, `omega2_0`, `v1_0`, `v3_0`, `theta_0`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Depth0 => "depth0",
            Self::Omega20 => "omega2_0",
            Self::V10 => "v1_0",
            Self::V30 => "v3_0",
            Self::Theta0 => "theta_0",
        }
    }

    /// The state it sets (index into `x, z, theta, Omega2, v1, v3`).
    pub fn state_index(self) -> usize {
        match self {
            Self::Depth0 => 1,
            Self::Omega20 => 3,
            Self::V10 => 4,
            Self::V30 => 5,
            Self::Theta0 => 2,
        }
    }
}

/// The state at t = 0 and `S(0)` (6 x (params + unknowns)): for [`InitialState::Trim`] the
/// state's theta, Omega2, v1, v3 are replaced by the steady glide of `fills0` for `glider`'s
/// parameters (x and z are kept from `y0`).
pub(crate) fn initial_sensitivity(
    mode: InitialState,
    glider: &TwinEngineGlider<f64, QuadraticHydro>,
    params: &[Parameter],
    unknowns: &[InitialUnknown],
    y0: &SVector<f64, 6>,
    fills0: (f64, f64),
) -> Result<(SVector<f64, 6>, DMatrix<f64>), SensitivityError> {
    let (p, q) = (params.len(), unknowns.len());
    let mut s0 = DMatrix::zeros(6, p + q);
    let mut y = *y0;
    if mode == InitialState::Trim {
        let trim = trim_at_fills(glider, fills0, params)?;
        for i in 2..6 {
            y[i] = trim.state[i];
        }
        for (j, d) in trim.d_state.iter().enumerate() {
            for i in 0..6 {
                s0[(i, j)] = d[i];
            }
        }
    }
    for (k, u) in unknowns.iter().enumerate() {
        s0[(u.state_index(), p + k)] = 1.0;
    }
    Ok((y, s0))
}
