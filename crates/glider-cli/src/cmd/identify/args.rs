//! The flags of `glider identify`.
use super::slocum::SlocumArgs;
use crate::cmd::flight_fit::{ColumnsArg, DbdArg};
use crate::common::{InitialGlide, ParamsArg};
use crate::observe::{InitialArg, ObserveArgs};
use lsq_ident::SavitzkyGolay;
use std::path::PathBuf;

/// The identification method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum MethodArg {
    /// The report's method (eqs. 13-14): smoothed derivatives, inverse dynamics, linear least
    /// squares. Biased by the noise in the derivatives and regressors.
    EquationError,
    /// Maximum likelihood: Gauss-Newton / Levenberg-Marquardt on the simulated outputs with
    /// exact sensitivities.
    OutputError,
}

/// Where output error starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum StartArg {
    /// The (hydrodynamics) values of the vehicle file.
    Params,
    /// The equation-error estimate from the same data.
    EquationError,
}

/// Where equation error takes theta from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ThetaArg {
    /// The data's `theta` column if it has one, else the integrated Omega2.
    Auto,
    /// Trapezoid integral of the measured Omega2 from the initial theta.
    Integrated,
    /// The data's `theta` column.
    Measured,
}

/// The least-squares backend.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum SolverArg {
    /// faer thin SVD.
    Faer,
    /// nalgebra SVD (rank) and Householder QR (solution).
    Nalgebra,
}

/// Which glider's model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ModelArg {
    /// The report's twin-engine glider, driven by a ballast schedule (--schedule, --data).
    Report,
    /// A Slocum, driven by its logged pump and battery (--data LOG.csv or --dbd FILES).
    Slocum,
}

/// Flags of `glider identify`.
#[derive(Debug, clap::Args)]
#[command(
    allow_negative_numbers = true,
    after_help = "Example:\n  glider simulate --params params/report-glider.toml --schedule examples/pulses.csv --duration 250 --out meas.csv\n  \
glider identify --params params/report-glider.toml --schedule examples/pulses.csv --data meas.csv --method output-error --json\n\n\
From a real experiment (pitch, depth and speed logged from t = 1 s, fills known):\n  \
glider identify --schedule S.csv --data log.csv --method output-error --outputs theta,depth,speed \\\n    \
--noise 2e-3,0.02,0.01 --initial-state trim --initial-fills 0.760028,0.310761 --out-params fit.toml\n\n\
meas.csv: header with t and one column per output of --outputs (default omega2,v1,v3; any order,\n\
extra columns allowed), SI units, times increasing; samples at t > 0 are fitted. Repeat\n\
--schedule S --data D to fit several experiments jointly (output error).\n\
--initial-state (default: known when every data file has a full t = 0 row with theta, omega2,\n\
v1, v3, fore_fill, aft_fill, as `glider simulate` writes; else trim when the fills are known;\n\
else known from the steady glide of --glide-angle-deg/--speed, with a warning):\n  \
known: the t = 0 row, else --initial-theta-deg/--initial-fills, else the steady glide of\n         \
--glide-angle-deg/--speed with the vehicle file's coefficients (a warning says so: biased\n         \
when those coefficients are a guess);\n  \
trim: the steady glide of the known fills (t = 0 row or --initial-fills) for the current\n        \
coefficients, recomputed at every iterate;\n  \
estimate: Omega2, v1, v3, theta at t = 0 estimated (omega2_0, v1_0, v3_0, theta_0).\n\
With depth an output, depth0 (the depth at t = 0) is estimated unless --initial-depth gives it."
)]
pub struct Args {
    /// Which glider: the report's (default) or a Slocum from its own log.
    #[arg(long, value_enum, default_value_t = ModelArg::Report)]
    pub(crate) model: ModelArg,
    #[command(flatten)]
    pub(crate) params: ParamsArg,
    /// Input schedule (CSV: t_start_s,fore_cmd_kg,aft_cmd_kg,max_rate_kg_per_s); repeat with
    /// --data for several experiments, paired in order.
    /// Required for the report's glider.
    #[arg(long, value_name = "S.csv")]
    pub(crate) schedule: Vec<PathBuf>,
    /// Measurements (CSV with t and one column per output); repeat with --schedule. With
    /// --model slocum: the flight log (the columns of `glider flight-fit --data` with
    /// battery_position_m).
    #[arg(long, value_name = "meas.csv")]
    pub(crate) data: Vec<PathBuf>,
    #[command(flatten)]
    pub(crate) columns: ColumnsArg,
    #[command(flatten)]
    pub(crate) dbd: DbdArg,
    #[command(flatten)]
    pub(crate) slocum: SlocumArgs,
    #[command(flatten)]
    pub(crate) observe: ObserveArgs,
    /// Output error: how the state at t = 0 is defined (see below; default known with a full
    /// t = 0 row, else trim when the initial fills are known).
    #[arg(long, value_enum)]
    pub(crate) initial_state: Option<InitialArg>,
    /// Output error: the parameters to estimate, comma separated (the others keep the vehicle
    /// file's values); default the six K's (k_l0,k_l,k_d0,k_d,k_m0,k_m). With --model slocum any
    /// of cd0, cd1, ah, mg, vg, epsilon, cm0, cm_alpha, cmq, gm, battery_offset, pump_lever,
    /// pitch_inertia; default cd0,mg,cm0,cm_alpha,battery_offset,gm.
    #[arg(long, value_name = "LIST")]
    pub(crate) estimate: Option<String>,
    /// Write the vehicle file with the estimates in place (TOML), for design, simulation or
    /// a redesign at the estimate.
    #[arg(long, value_name = "fit.toml")]
    pub(crate) out_params: Option<PathBuf>,
    /// Identification method (required for the report's glider; the Slocum model is
    /// identified by output error).
    #[arg(long, value_enum)]
    pub(crate) method: Option<MethodArg>,
    /// Duration of the experiment (s) (default: the last sample time); samples after it are
    /// errors.
    #[arg(long, value_name = "T")]
    pub(crate) duration: Option<f64>,
    /// Initial pitch (deg), when the data have no t = 0 row with a theta column.
    #[arg(long, value_name = "DEG", allow_hyphen_values = true)]
    pub(crate) initial_theta_deg: Option<f64>,
    /// Initial fore and aft fills (kg), when the data have no t = 0 row with fill columns.
    #[arg(long, value_name = "F,A", allow_hyphen_values = true)]
    pub(crate) initial_fills: Option<String>,
    #[command(flatten)]
    pub(crate) initial: InitialGlide,
    /// Output error: start from the vehicle file's coefficients or the equation-error estimate.
    #[arg(long, value_enum, default_value_t = StartArg::Params)]
    pub(crate) start: StartArg,
    /// Output error: fixed noise standard deviations, one per output of --outputs in its units,
    /// for the weights (default: estimated from the residuals, maximum likelihood).
    #[arg(long, value_name = "S1,S2,...", allow_hyphen_values = true)]
    pub(crate) noise: Option<String>,
    /// Output error: relative tolerance of the integration of outputs and sensitivities.
    #[arg(long, default_value = "1e-10")]
    pub(crate) rtol: f64,
    /// Output error: absolute tolerance of the integration.
    #[arg(long, default_value = "1e-12")]
    pub(crate) atol: f64,
    /// Output error: the most Gauss-Newton iterations (1 to 10000).
    #[arg(long, value_name = "N", default_value_t = 50, value_parser = counted(1, 10_000))]
    pub(crate) max_iterations: usize,
    /// Equation error: half width h of the Savitzky-Golay window (2h + 1 samples; 1 to 1000).
    #[arg(long, value_name = "H", default_value_t = 5, value_parser = counted(1, SavitzkyGolay::MAX_HALF_WIDTH as u64))]
    pub(crate) sg_half_width: usize,
    /// Equation error: degree of the Savitzky-Golay polynomial (1 to 6).
    #[arg(long, value_name = "D", default_value_t = 3, value_parser = counted(1, 6))]
    pub(crate) sg_degree: usize,
    /// Equation error: where theta comes from.
    #[arg(long, value_enum, default_value_t = ThetaArg::Auto)]
    pub(crate) theta: ThetaArg,
    /// Lags summed by the colored-residual correction (default ceil(sqrt(N)); 0 to 10000000,
    /// clipped to N - 1).
    #[arg(long, value_name = "L", value_parser = counted(0, sensitivity::MAX_SAMPLES as u64))]
    pub(crate) lags: Option<usize>,
    /// Least-squares backend.
    #[arg(long, value_enum, default_value_t = SolverArg::Faer)]
    pub(crate) solver: SolverArg,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    pub(crate) json: bool,
}

/// A parser of an integer flag in `lo..=hi` (clap names the flag, the value and the range).
fn counted(lo: u64, hi: u64) -> clap::builder::RangedU64ValueParser<usize> {
    clap::builder::RangedU64ValueParser::<usize>::new().range(lo..=hi)
}
