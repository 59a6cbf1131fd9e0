//! What a calibration returns: the estimates with their standard errors and correlations,
//! the fit's diagnostics, and the estimates per segment.
use super::model::{FlightParam, FlightParams};
use nalgebra::DMatrix;

/// A pair whose correlation exceeds this in magnitude is reported as not separately identifiable.
pub const CORRELATION_LIMIT: f64 = 0.999;

/// Modelled against ADCP speed through water over the window samples that have one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AdcpComparison {
    /// rms of U_model - U_adcp (m/s).
    pub rms: f64,
    /// Mean of U_model - U_adcp (m/s).
    pub bias: f64,
    /// Samples compared.
    pub samples: usize,
}

/// The estimate of the per-segment constant on one segment.
#[derive(Debug, Clone, PartialEq)]
pub struct SegmentEstimate {
    /// The segment's label.
    pub label: String,
    /// Time of its first and last sample `[s]`.
    pub time_s: (f64, f64),
    /// Window samples fitted in it.
    pub samples: usize,
    /// The estimate (unit of the constant).
    pub value: f64,
    /// Its standard error.
    pub std_error: f64,
    /// rms of w - dh/dt over its samples (m/s).
    pub rms_vertical_speed: f64,
}

/// The result of a calibration.
#[derive(Debug, Clone, PartialEq)]
pub struct FlightFit {
    /// All constants at the optimum (fitted and fixed). In a per-segment fit the per-segment
    /// constant holds the mean of the segment estimates (used outside every segment).
    pub params: FlightParams,
    /// The fitted shared parameters, in the order of the configuration.
    pub names: Vec<FlightParam>,
    /// Their values.
    pub values: Vec<f64>,
    /// Standard errors sqrt(s^2 diag (J^T J)^-1), s^2 = |r|^2 / (m - n). They treat the
    /// residuals as independent, which 1-Hz flight data are not: read them as lower bounds.
    pub std_error: Vec<f64>,
    /// Correlation matrix of the shared estimates.
    pub correlation: DMatrix<f64>,
    /// rms of w - dh/dt over the window (m/s).
    pub rms_vertical_speed: f64,
    /// Samples in the depth window (and, per segment, in a segment).
    pub samples_used: usize,
    /// Window samples where the model does not fly at the optimum (U = w = 0): no steady
    /// flight (the steady model), at rest (the dynamic model).
    pub samples_without_flight: usize,
    /// Window samples diving (pitch < 0, dh/dt < -[`MOVING_SPEED`](crate::MOVING_SPEED)) and climbing.
    pub dives_and_climbs: (usize, usize),
    /// Condition number of the column-scaled Jacobian at the optimum.
    pub condition_number: f64,
    /// Modelled against ADCP speed (window samples with an ADCP value), if the log has them.
    pub adcp: Option<AdcpComparison>,
    /// Pairs that cannot be separately identified (|correlation| > [`CORRELATION_LIMIT`]).
    pub unidentifiable_pairs: Vec<(FlightParam, FlightParam, f64)>,
    /// What the data determine poorly (see the module doc), one sentence each.
    pub warnings: Vec<String>,
    /// Levenberg-Marquardt iterations (accepted and rejected steps).
    pub iterations: usize,
    /// The per-segment constant, if any, and its estimate per segment.
    pub per_segment: Option<(FlightParam, Vec<SegmentEstimate>)>,
    /// Constants of each segment (empty without segments).
    pub segment_params: Vec<FlightParams>,
    /// Segment of every log sample (empty without segments).
    pub segment_of_sample: Vec<Option<usize>>,
}

impl FlightFit {
    /// The per-segment table as CSV (`None` without segments): one row per segment,
    /// `segment,start_s,end_s,samples,<q>,<q>_std_error,` the shared fitted constants and their
    /// standard errors (the same on every row), `rms_w_m_s`; numbers in the shortest form that
    /// reads back to the same double (pandas, MATLAB's `readtable`).
    pub fn segments_csv(&self) -> Option<String> {
        use std::fmt::Write;
        let (q, est) = self.per_segment.as_ref()?;
        let mut s = format!("segment,start_s,end_s,samples,{q},{q}_std_error");
        for n in &self.names {
            let _ = write!(s, ",{n},{n}_std_error");
        }
        s.push_str(",rms_w_m_s\n");
        for e in est {
            let _ = write!(
                s,
                "{},{:?},{:?},{},{:?},{:?}",
                e.label, e.time_s.0, e.time_s.1, e.samples, e.value, e.std_error
            );
            for (v, se) in self.values.iter().zip(&self.std_error) {
                let _ = write!(s, ",{v:?},{se:?}");
            }
            let _ = writeln!(s, ",{:?}", e.rms_vertical_speed);
        }
        Some(s)
    }

    /// One sentence per pair that cannot be separately identified, then the warnings.
    pub fn identifiability_notes(&self) -> Vec<String> {
        let pairs = self.unidentifiable_pairs.iter().map(|(a, b, r)| {
            let why = if matches!((a, b), (FlightParam::Mg, FlightParam::Vg) | (FlightParam::Vg, FlightParam::Mg)) {
                ": they enter only through rho V_g - m_g, so they trade off unless the density varies \
                 strongly or another constraint fixes one"
            } else {
                ""
            };
            format!("{a} and {b} cannot be separately identified (correlation {r:.6}){why}")
        });
        pairs.chain(self.warnings.iter().cloned()).collect()
    }

    /// The sets of constants of the calibration and the set of every one of `samples` log
    /// samples: one set per segment and, last, [`params`](Self::params) for the samples
    /// outside every segment (only that one without segments), as [`params_for`](Self::params_for)
    /// assigns them.
    pub fn sets(&self, samples: usize) -> (Vec<FlightParams>, Vec<usize>) {
        let mut sets = self.segment_params.clone();
        let outside = sets.len();
        sets.push(self.params);
        let set_of =
            (0..samples).map(|i| self.segment_of_sample.get(i).copied().flatten().unwrap_or(outside)).collect();
        (sets, set_of)
    }

    /// The constants that apply to log sample `i` (its segment's, or [`params`](Self::params)).
    pub fn params_for(&self, i: usize) -> &FlightParams {
        match self.segment_of_sample.get(i) {
            Some(Some(s)) => &self.segment_params[*s],
            _ => &self.params,
        }
    }
}
