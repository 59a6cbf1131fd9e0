//! Flight models of real gliders calibrated on their own logs, behind the [`FlightModel`] trait.
//! The model here is the steady-state Slocum model of Merckelbach, Berger, Krahmann, Dengler &
//! Carpenter (2019), *A dynamic flight model for Slocum gliders and implications for turbulence
//! microstructure measurements*, J. Atmos. Oceanic Technol. 36(2), 281-296, section 2, with the
//! constants of gliderflight 1.2.1.
//!
//! * [`FlightModel`]: the per-sample model behind every fit (inputs -> U, alpha, w with exact
//!   parameter derivatives), implemented by the steady Slocum model [`SteadySlocum`].
//! * [`model`]: buoyancy, lift and drag, the steady angle of attack per sample, w and U with
//!   exact parameter derivatives.
//! * [`FlightLog`]: the CSV log (robust to what real files hold, [`LogReport`]) and dh/dt from
//!   pressure; [`clean`]: strictly increasing time stamps; [`FlightLog::from_columns`]: the same
//!   log from columns of numbers (the Python bindings' arrays), without text in between.
//! * [`FitConfig`], [`calibrate`], [`FlightFit`]: nonlinear least squares through a [`LeastSquares`](lsq_solver::LeastSquares)
//!   solver, standard errors, correlations and identifiability notes; [`calibrate_segments`]
//!   with one volume or mass per dive or per period ([`profiles`]).
//! * [`FlightTrace`]: the flight along the whole mission (U, alpha, w, vertical water velocity).
//! * [`Calibration`]: the calibration as a TOML section, written and read back.
//! * [`KForm`]: the result as the K coefficients of the dynamic model and a `[hydrodynamics]`
//!   section.
//! * [`FlightReport`]: a calibration as `glider flight-fit --json` and the Python bindings
//!   report it.
//!
//! ```
//! use glider_flight::{FlightInput, FlightLog, FlightParams, model::steady_flight};
//! // A dive at -26 deg pitch with the pump at -230 cc, gliderflight's default constants.
//! let p = FlightParams::default();
//! let f = steady_flight(&p, &FlightInput { pitch: -0.45, rho: 1006.0, pressure_pa: 2e5, dv_m3: -230e-6 });
//! assert!(f.flies && f.w < 0.0 && f.alpha < 0.0);
//! let csv = "time_s,pressure_bar,pitch_rad,buoyancy_change_cc,density_kg_m3\n\
//!            0,1.0,-0.45,-230,1006\n1,1.001,-0.45,-230,1006\n2,1.002,-0.45,-230,1006\n";
//! let log = FlightLog::from_csv_str(csv, "dive.csv").unwrap();
//! let w = log.observed_vertical_speed(1004.0);
//! assert!((w[1] + 100.0 / (1004.0 * 9.81)).abs() < 1e-12); // 100 Pa/s down
//! ```
mod adcp;
mod bounded;
mod calibration;
mod choice;
pub mod clean;
mod columns;
mod config;
pub mod dynamic;
mod fit;
mod flight_model;
mod k_form;
mod log;
pub mod model;
mod ode;
mod problem;
pub mod profiles;
mod report;
mod result;
pub mod rigid;
mod static_pitch;
mod trace;

pub use adcp::{MATCH_S, read_adcp};
pub use bounded::{MAX_LINE_BYTES, MAX_LOG_BYTES};
pub use calibration::{Calibration, CalibrationError};
pub use choice::{ChoiceError, DynamicSettings, SlocumFlight};
pub use config::FitConfig;
pub use dynamic::DynamicSlocum;
pub use fit::{
    CONDITION_WARNING, MAX_MEDIAN_SPEED, MOVING_SPEED, SlocumModel, adcp_difference, calibrate, calibrate_segments,
    calibrate_segments_with, calibrate_with, compare_adcp,
};
pub use flight_model::{FlightModel, SampleFlight, Series, SteadySlocum};
pub use k_form::KForm;
pub use log::{
    ADCP_COLUMN, BATTERY_COLUMN, BATTERY_RANGE_M, ClockStep, ColumnMap, DENSITY_RANGE_KG_M3, FlightLog, LogError,
    LogReport, MAX_BUOYANCY_CHANGE_CC, MAX_TIME_S, PRESSURE_RANGE_BAR, REQUIRED_COLUMNS,
};
pub use model::{FlightInput, FlightParam, FlightParams, SteadyFlight};
pub use report::{
    ALL_PARAMS, AdcpReport, CorrelationReport, DivesAndClimbs, FlightReport, PerSegmentReport, SegmentReport,
};
pub use result::{AdcpComparison, CORRELATION_LIMIT, FlightFit, SegmentEstimate};
pub use static_pitch::{StaticPitch, fit_static_pitch};
pub use trace::{FlightTrace, TRACE_HEADER};

use lsq_solver::LsqError;
use thiserror::Error;

/// Everything that can stop a flight-model calibration.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum FlightError {
    /// The log could not be read.
    #[error(transparent)]
    Log(#[from] LogError),
    /// A parameter name that the model does not have.
    #[error("unknown parameter `{name}` (expected one of cd0, cd1, ah, mg, vg, epsilon, s, ar, sweep)")]
    UnknownParameter {
        /// The name given.
        name: String,
    },
    /// A parameter that may be set but not fitted.
    #[error("`{name}` cannot be fitted (fittable: cd0, cd1, ah, mg, vg, epsilon)")]
    NotFittable {
        /// The parameter.
        name: &'static str,
    },
    /// A parameter listed twice among the fitted ones.
    #[error("`{name}` is listed twice among the fitted parameters")]
    Repeated {
        /// The parameter.
        name: &'static str,
    },
    /// An output listed twice among the fitted ones.
    #[error("output `{name}` is listed twice")]
    RepeatedOutput {
        /// The output.
        name: &'static str,
    },
    /// A logged input outside what the vehicle file says the vehicle can do.
    #[error(
        "{source_name}: sample at time_s {time_s}: {column} = {value} {unit} is outside the vehicle's \
         {what} [{min}, {max}] {unit} (vehicle file: {keys})"
    )]
    OutsideVehicle {
        /// The log's name.
        source_name: String,
        /// Time of the first such sample (s).
        time_s: f64,
        /// The log's column.
        column: &'static str,
        /// The logged value.
        value: f64,
        /// Its unit.
        unit: &'static str,
        /// What the range is.
        what: &'static str,
        /// Lower end.
        min: f64,
        /// Upper end.
        max: f64,
        /// The vehicle file's keys of the range.
        keys: &'static str,
    },
    /// No parameter to fit.
    #[error("no parameter to fit (give at least one of cd0, cd1, ah, mg, vg, epsilon)")]
    NothingToFit,
    /// A value outside its range.
    #[error("{name} = {value}: must be {range}")]
    InvalidValue {
        /// The parameter or setting.
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// The valid range.
        range: &'static str,
    },
    /// A depth window with min >= max or non-finite ends.
    #[error("depth window {min}..{max} m: need finite min < max")]
    BadWindow {
        /// Lower end (m).
        min: f64,
        /// Upper end (m).
        max: f64,
    },
    /// Too few samples in the depth window.
    #[error("depth window {min}..{max} m (pressure in dbar) holds {samples} samples; need at least {needed}")]
    EmptyWindow {
        /// Lower end (m).
        min: f64,
        /// Upper end (m).
        max: f64,
        /// Samples inside.
        samples: usize,
        /// Samples needed (fitted parameters + 1).
        needed: usize,
    },
    /// The window holds no diving or climbing sample: a log at constant depth determines
    /// nothing of the flight.
    #[error(
        "no vertical motion in the depth window: none of its {samples} samples dives or climbs faster than \
         0.02 m/s (rms dh/dt {rms:.4} m/s); the flight parameters cannot be determined from this log"
    )]
    NoVerticalMotion {
        /// Window samples.
        samples: usize,
        /// rms of dh/dt over them (m/s).
        rms: f64,
    },
    /// The window's vertical speed is beyond any glider's: the log's units are wrong.
    #[error(
        "the median |dh/dt| over the depth window is {median:.3e} m/s, beyond any glider's (at most \
         {MAX_MEDIAN_SPEED} m/s; they fly at 0.05-0.3 m/s): are time_s in seconds and pressure_bar in bar?"
    )]
    ImplausibleSpeed {
        /// The median |dh/dt| over the window samples (m/s).
        median: f64,
    },
    /// A per-segment fit with no segment (no dive found, or none with window samples).
    #[error("no segment to fit (no dive or climb was found, or none has a sample in the depth window)")]
    NoSegments,
    /// A segment without samples in the depth window.
    #[error("segment `{label}` has no sample in the depth window {min}..{max} m: its constant cannot be fitted")]
    EmptySegment {
        /// The segment's label.
        label: String,
        /// Lower end (m).
        min: f64,
        /// Upper end (m).
        max: f64,
    },
    /// An ADCP constraint on a log without the `u_adcp_m_s` column.
    #[error("an ADCP weight was given but the log has no u_adcp_m_s column")]
    NoAdcp,
    /// The Jacobian is rank deficient: the named parameters cannot be separately identified.
    #[error(
        "parameters [{}] cannot be separately identified from this log (the Jacobian of the {fitted} fitted \
         parameters is rank deficient): fix one of them with --set or add a constraint",
        .involved.join(", ")
    )]
    NotIdentifiable {
        /// The parameters in the null space.
        involved: Vec<String>,
        /// Number of fitted parameters.
        fitted: usize,
    },
    /// A linear least-squares step failed.
    #[error("least-squares step: {0}")]
    Lsq(Box<LsqError>),
    /// The integration of a dynamic model failed.
    #[error("the flight's integration stopped at t = {time_s} s: {reason}")]
    Integration {
        /// Time reached (s).
        time_s: f64,
        /// Why.
        reason: String,
    },
    /// Levenberg-Marquardt did not converge.
    #[error("no convergence after {iterations} iterations (cost {cost:e})")]
    NoConvergence {
        /// Iterations done.
        iterations: usize,
        /// Sum of squared residuals reached.
        cost: f64,
    },
}
