//! Exact output sensitivities of the twin-engine glider, the Fisher information of sampled
//! outputs and the design criteria of optimal input design (docs/model.md, "Sensitivities and
//! information").
//!
//! The sensitivities `S(t) = dy/dp` of the outputs `y = (Omega2, v1, v3)` to any set of model
//! parameters are exact: the variational equation `S' = (df/dy) S + df/dp` is integrated with
//! the state by the same adaptive integrator that simulates, whose error test covers every
//! sensitivity as it covers the state; no finite differences anywhere. Two propagations
//! ([`SensitivityMethod`]): for hydrodynamic coefficients, the variational equations in closed
//! form (`glider_model::tangent`); for any parameter set, forward-mode dual numbers
//! (`num_dual::DualSVec64<N>`) through the same generic right-hand side that simulates. The
//! tests hold the two against each other and against finite differences.
//!
//! * [`Experiment`]: the vehicle, the parameter set, the noise model and the sampling.
//! * [`Checkpoint`]: (time, state, sensitivity, information) after a prefix of the schedule,
//!   from which the next stage is evaluated without re-simulating the prefix.
//! * [`FisherInfo`]: the information matrix `F = sum_k S_k^T R^-1 S_k` and its Cramer-Rao bounds.
//! * [`DesignCriterion`]: the A-, D- and E-optimal costs, with singular information reported as
//!   an error naming the coefficients that cannot be identified.
//! * [`ExperimentSpec`]: one description of an experiment (sensors, parameters, sampling, the
//!   depth at t = 0) with its [`InitialCondition`], which [`Experiment::with_spec`] applies.
//! * [`FisherReport`]: the matrix, bounds and criteria of one experiment, as `glider fisher
//!   --json` and the Python bindings report them.
#![deny(missing_docs)]

mod criteria;
mod error;
mod evaluate;
mod experiment;
mod fisher;
mod identifiable;
mod initial;
mod noise;
mod normal;
mod propagate;
mod report;
mod spec;

pub use criteria::{AOptimal, DOptimal, DesignCriterion, EOptimal};
pub use error::SensitivityError;
pub use experiment::{Checkpoint, Experiment, MAX_SAMPLES, SensitivityMethod, SensitivitySample};
pub use fisher::FisherInfo;
pub use glider_model::Parameter;
pub use glider_model::{Output, OutputSet};
pub use identifiable::check_identifiable;
pub use initial::{InitialState, InitialUnknown};
pub use noise::{NoiseModel, Sensors};
pub use normal::{NormalStream, add_noise, standard_normals};
pub use propagate::{BaseFills, DirectionalInfo, information_directional};
pub use report::{Criteria, FisherReport, OutputsReport};
pub use spec::{ExperimentSpec, InitialCondition};
