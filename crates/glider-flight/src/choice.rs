//! The Slocum's flight models chosen at run time (`--model steady|dynamic`, a calibration
//! file's `model` key): one type that is either, implementing [`FlightModel`] by delegation.
use crate::FlightError;
use crate::dynamic::DynamicSlocum;
use crate::flight_model::{FlightModel, SampleFlight, Series, SteadySlocum};
use crate::model::{FlightInput, FlightParam, FlightParams};

/// The steady or the forced dynamic Slocum model.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum SlocumFlight {
    /// The steady state of every sample ([`SteadySlocum`]).
    #[default]
    Steady,
    /// The forced dynamic model ([`DynamicSlocum`]).
    Dynamic(DynamicSlocum),
}

impl SlocumFlight {
    /// `steady` or `dynamic`.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Steady => "steady",
            Self::Dynamic(_) => "dynamic",
        }
    }
}

impl FlightModel for SlocumFlight {
    type Param = FlightParam;
    type Params = FlightParams;
    type Input = FlightInput;

    fn fittable(&self) -> &'static [FlightParam] {
        &FlightParam::FITTABLE
    }

    fn get(&self, p: &FlightParams, q: FlightParam) -> f64 {
        p.get(q)
    }

    fn set(&self, p: &mut FlightParams, q: FlightParam, value: f64) -> Result<(), FlightError> {
        p.set(q, value)
    }

    fn flight(&self, p: &FlightParams, x: &FlightInput, wrt: &[FlightParam], continuation: bool) -> SampleFlight {
        match self {
            Self::Steady => SteadySlocum.flight(p, x, wrt, continuation),
            Self::Dynamic(m) => m.flight(p, x, wrt, continuation),
        }
    }

    fn flights(
        &self,
        series: &Series<'_, FlightInput, FlightParams>,
        at: &[usize],
        wrt: &[FlightParam],
        per: Option<(FlightParam, usize)>,
        continuation: bool,
    ) -> Result<Vec<SampleFlight>, FlightError> {
        match self {
            Self::Steady => SteadySlocum.flights(series, at, wrt, per, continuation),
            Self::Dynamic(m) => m.flights(series, at, wrt, per, continuation),
        }
    }

    fn has_continuation(&self) -> bool {
        match self {
            Self::Steady => SteadySlocum.has_continuation(),
            Self::Dynamic(m) => m.has_continuation(),
        }
    }
}
