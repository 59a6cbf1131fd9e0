//! Vertical-plane dynamics of an underwater glider (Leonard & Graver 2001), in the general
//! movable-mass form and in the twin-buoyancy-engine form of the 2007 input-design report.
//!
//! * [`params`]: vehicle and hydrodynamic parameters, read from the vehicle TOML file and
//!   validated.
//! * [`hydro`]: the [`HydrodynamicModel`] trait and the quadratic model of report eq. 9.
//! * [`general`]: the 11-state Leonard-Graver model with controls `u1, u3, u4`.
//! * [`twin`]: the report's glider, 6 states driven by the two engine fills.
//! * [`steady`]: steady glides from `(xi, V)` or `(xi, m0)`; [`report`]: one as a report.
//! * [`tangent`]: the twin-engine glider's variational equations in closed form, for fast
//!   sensitivities to the hydrodynamic coefficients.
//! * [`observe`]: what a glider measures ([`Output`]: omega2, v1, v3, theta, depth, speed,
//!   alpha, w) as functions of the state with exact gradients ([`ObservationModel`]).
//! * [`trim`]: the steady glide at given fills and its derivative with respect to the
//!   parameters (implicit function theorem).
//! * [`integrate`]: fixed-step RK4 and adaptive Dormand-Prince 8(5,3) and 5(4) with dense
//!   output, all stopping exactly at the input's breakpoints.
//! * [`simulate`]: runs of the twin-engine glider sampled on an output grid.
//! * [`example`]: the four-stage 250-s experiment of the docs, tests and benchmarks.
//!
//! Every right-hand side is written once, generic over the [`Scalar`] type: `f64` for
//! simulation and `num_dual` dual numbers for exact sensitivities of exactly the same code.
#![deny(missing_docs)]

pub mod error;
pub mod example;
pub mod general;
pub mod hydro;
pub mod integrate;
pub mod observe;
pub mod parameter;
pub mod params;
pub mod report;
pub mod run_report;
mod scalar;
pub mod simulate;
pub mod six_dof;
mod slot;
pub mod steady;
pub mod tangent;
pub mod trim;
pub mod twin;
mod vehicle;

pub use error::ModelError;
pub use hydro::{HydroForces, HydroPartials, HydrodynamicModel, QuadraticHydro};
pub use observe::{ObservationModel, Output, OutputSet};
pub use parameter::Parameter;
pub use params::VehicleFile;
pub use scalar::Scalar;
pub use steady::{GlideSpec, SteadyGlide};
pub use twin::TwinEngineGlider;
pub use vehicle::Vehicle;

/// Re-export of the actuator crate whose fills drive the twin-engine glider.
pub use ballast_actuator;
