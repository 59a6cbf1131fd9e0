//! The initial state as the experiment defines it, and its sensitivity `S(0) = d state(0)/dp`
//! (docs/model.md, "The initial state").
//!
//! * [`InitialState::Known`]: the state at t = 0 is given and depends on no parameter,
//!   `S(0) = 0`.
//! * [`InitialState::Trim`]: the glider starts in the steady glide that its known fills hold
//!   for the current parameters (`glider_model::trim`): theta, v1, v3 at t = 0 follow the
//!   coefficients, `S(0)` is their implicit-function derivative. When the glide angle and
//!   speed are known instead of the fills, the fills follow the coefficients too, and their
//!   derivative enters the dynamics until each engine reaches a command.
//! * [`InitialState::Estimate`]: `Omega2, v1, v3, theta` at t = 0 are extra unknowns
//!   (`omega2_0, v1_0, v3_0, theta_0`), each with a unit column of `S(0)`.
//!
//! When depth is an output, its offset `depth0 = z(0)` is an extra unknown unless it is given
//! (a unit column on z: z enters no other equation).
use crate::SensitivityError;
use glider_model::trim::{trim_at_fills, trim_at_glide};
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

/// The start of a propagation: state, fills and their sensitivities at t = 0.
pub(crate) struct Start {
    pub state: SVector<f64, 6>,
    /// `S(0)` (6 x (params + unknowns)).
    pub sens: DMatrix<f64>,
    pub fills: (f64, f64),
    /// `d fills(0) / dp` (2 x (params + unknowns)).
    pub fill_sens: DMatrix<f64>,
}

/// The state at t = 0 and `S(0)`: for [`InitialState::Trim`] the state's theta, Omega2, v1,
/// v3 are replaced by the steady glide of `fills0` for `glider`'s parameters (x and z are
/// kept from `y0`), or, with `glide = Some((xi, speed))`, by the steady glide of that angle
/// and speed, whose fills replace `fills0` and carry their own derivative.
pub(crate) fn initial_sensitivity(
    mode: InitialState,
    glide: Option<(f64, f64)>,
    glider: &TwinEngineGlider<f64, QuadraticHydro>,
    params: &[Parameter],
    unknowns: &[InitialUnknown],
    y0: &SVector<f64, 6>,
    fills0: (f64, f64),
) -> Result<Start, SensitivityError> {
    let (p, q) = (params.len(), unknowns.len());
    let mut s0 = DMatrix::zeros(6, p + q);
    let mut fill_sens = DMatrix::zeros(2, p + q);
    let mut y = *y0;
    let mut fills = fills0;
    if mode == InitialState::Trim {
        let (state, d_state) = match glide {
            None => {
                let trim = trim_at_fills(glider, fills0, params)?;
                (trim.state, trim.d_state)
            }
            Some((xi, speed)) => {
                let trim = trim_at_glide(glider, xi, speed, params)?;
                fills = trim.fills;
                for (j, d) in trim.d_fills.iter().enumerate() {
                    fill_sens[(0, j)] = d[0];
                    fill_sens[(1, j)] = d[1];
                }
                (trim.state, trim.d_state)
            }
        };
        for i in 2..6 {
            y[i] = state[i];
        }
        for (j, d) in d_state.iter().enumerate() {
            for i in 0..6 {
                s0[(i, j)] = d[i];
            }
        }
    }
    for (k, u) in unknowns.iter().enumerate() {
        s0[(u.state_index(), p + k)] = 1.0;
    }
    Ok(Start { state: y, sens: s0, fills, fill_sens })
}
