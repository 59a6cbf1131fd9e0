//! The full Slocum model: the vertical-plane rigid-body equations of a glider with a sliding
//! pitch battery and a buoyancy pump, driven by the *logged* pump, battery, density and
//! pressure, predicting the pitch, the depth and the speed through water (`equations`), its
//! trim (`trim`), its flight along a log with exact sensitivities (`flight`), the vehicle file
//! ([`SlocumVehicle`]) and the output-error identification of its parameters (`fit`), jointly
//! or dive by dive (`per_dive`).
mod equations;
mod fit;
mod flight;
mod per_dive;
mod report;
mod trim;
mod vehicle;

pub use equations::Drive;
pub use fit::{Output, OutputMisfit, RigidConfig, RigidEstimate, RigidFit, UnknownOutput, identify_rigid};
pub use flight::{Flown, Logged, MAX_ESTIMATED, Plan, fly_plain};
pub use per_dive::{DiveFit, DiveReport, PerDiveReport, Spread, identify_rigid_per_dive};
pub use report::{
    EstimateReport, OutputReport, PitchComparison, RIGID_TRACE_HEADER, RigidReport, STATIC_MIN_PITCH_DEG,
    SpeedComparison, compare_pitch, compare_speed, trace_csv,
};
pub use trim::{NoTrim, Trim, trim};
pub use vehicle::{Added, AddedSource, RigidParam, SlocumVehicle, UnknownRigidParam, VehicleError};

#[cfg(test)]
mod tests;
