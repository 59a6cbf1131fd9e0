//! A calibration as a report: the fitted constants, their standard errors and correlations,
//! the misfit, the K form and the identifiability notes, in the form the `glider flight-fit
//! --json` output and the Python bindings share.
use super::{FlightFit, FlightParam, KForm, SegmentEstimate};
use serde::Serialize;
use std::collections::BTreeMap;

/// Every constant of the model, in the order reports list them.
pub const ALL_PARAMS: [FlightParam; 9] = [
    FlightParam::Cd0,
    FlightParam::Cd1,
    FlightParam::Ah,
    FlightParam::Mg,
    FlightParam::Vg,
    FlightParam::Epsilon,
    FlightParam::S,
    FlightParam::Ar,
    FlightParam::Sweep,
];

/// The correlation matrix of the estimates with the names of its rows.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CorrelationReport {
    /// The fitted parameters, in the order of the rows.
    pub parameters: Vec<&'static str>,
    /// The matrix, by rows.
    pub matrix: Vec<Vec<f64>>,
}

/// Modelled against ADCP speed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AdcpReport {
    /// rms of U_model - U_adcp (m/s).
    pub rms: f64,
    /// Mean of U_model - U_adcp (m/s).
    pub bias: f64,
    /// Samples compared.
    pub samples: usize,
}

/// Window samples diving (pitch < 0 and sinking) and climbing.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DivesAndClimbs {
    /// Window samples diving.
    pub dives: usize,
    /// Window samples climbing.
    pub climbs: usize,
}

/// One segment's estimate of the per-segment constant.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SegmentReport {
    /// The segment's label (`dive 3`, `hours 0-6`, ...).
    pub label: String,
    /// Start of the segment `[s]`.
    pub start_time_s: f64,
    /// End of the segment `[s]`.
    pub end_time_s: f64,
    /// Window samples in the segment.
    pub samples: usize,
    /// The estimate (units of the constant).
    pub value: f64,
    /// Its standard error.
    pub std_error: f64,
    /// rms of w - dh/dt in the segment (m/s).
    pub rms_vertical_speed: f64,
}

impl From<&SegmentEstimate> for SegmentReport {
    fn from(e: &SegmentEstimate) -> Self {
        Self {
            label: e.label.clone(),
            start_time_s: e.time_s.0,
            end_time_s: e.time_s.1,
            samples: e.samples,
            value: e.value,
            std_error: e.std_error,
            rms_vertical_speed: e.rms_vertical_speed,
        }
    }
}

/// The constant fitted per segment and its estimates.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PerSegmentReport {
    /// The constant (`vg` or `mg`).
    pub parameter: &'static str,
    /// One estimate per segment, in time order.
    pub segments: Vec<SegmentReport>,
}

/// One calibration, reported.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FlightReport {
    /// Fitted values by name (units of each constant).
    pub fitted: BTreeMap<&'static str, f64>,
    /// Standard errors by name.
    pub std_error: BTreeMap<&'static str, f64>,
    /// Correlations of the estimates.
    pub correlation: CorrelationReport,
    /// rms of w - dh/dt over the window (m/s).
    pub rms_vertical_speed: f64,
    /// Samples in the depth window.
    pub samples_used: usize,
    /// Window samples without steady flight at the optimum.
    pub samples_without_flight: usize,
    /// Window samples diving and climbing.
    pub dives_and_climbs: DivesAndClimbs,
    /// Condition number of the column-scaled Jacobian at the optimum.
    pub condition_number: f64,
    /// Levenberg-Marquardt iterations.
    pub iterations: usize,
    /// Every constant at the optimum, fitted or fixed.
    pub parameters: BTreeMap<&'static str, f64>,
    /// Wing lift slope a_w (1/rad).
    pub a_w: f64,
    /// K_L0 (kg/m).
    pub k_l0: f64,
    /// K_L (kg/m/rad).
    pub k_l: f64,
    /// K_D0 (kg/m).
    pub k_d0: f64,
    /// K_D (kg/m/rad^2).
    pub k_d: f64,
    /// Reference density of the K form (kg/m^3).
    pub rho0: f64,
    /// Modelled against ADCP speed, when the log has it.
    pub adcp: Option<AdcpReport>,
    /// One sentence per pair of constants that cannot be separately identified.
    pub identifiability: Vec<String>,
    /// What the data determine poorly, one sentence each.
    pub warnings: Vec<String>,
    /// The per-segment estimates, when one constant is fitted per dive or period.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub per_segment: Option<PerSegmentReport>,
}

impl FlightReport {
    /// The report of `fit`, with its K form `k`.
    pub fn new(fit: &FlightFit, k: &KForm) -> Self {
        let by_name = |values: &[f64]| fit.names.iter().map(|q| q.name()).zip(values.iter().copied()).collect();
        let n = fit.names.len();
        Self {
            fitted: by_name(&fit.values),
            std_error: by_name(&fit.std_error),
            correlation: CorrelationReport {
                parameters: fit.names.iter().map(|q| q.name()).collect(),
                matrix: (0..n).map(|i| fit.correlation.row(i).iter().copied().collect()).collect(),
            },
            rms_vertical_speed: fit.rms_vertical_speed,
            samples_used: fit.samples_used,
            samples_without_flight: fit.samples_without_flight,
            dives_and_climbs: DivesAndClimbs { dives: fit.dives_and_climbs.0, climbs: fit.dives_and_climbs.1 },
            condition_number: fit.condition_number,
            iterations: fit.iterations,
            parameters: ALL_PARAMS.iter().map(|q| (q.name(), fit.params.get(*q))).collect(),
            a_w: fit.params.a_w(),
            k_l0: k.k_l0,
            k_l: k.k_l,
            k_d0: k.k_d0,
            k_d: k.k_d,
            rho0: k.rho0,
            adcp: fit.adcp.map(|c| AdcpReport { rms: c.rms, bias: c.bias, samples: c.samples }),
            identifiability: fit.identifiability_notes(),
            warnings: fit.warnings.clone(),
            per_segment: fit.per_segment.as_ref().map(|(q, est)| PerSegmentReport {
                parameter: q.name(),
                segments: est.iter().map(SegmentReport::from).collect(),
            }),
        }
    }
}
