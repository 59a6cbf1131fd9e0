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

/// The dynamic model's settings as a front end takes them (`None`: the default).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DynamicSettings {
    /// Added mass along the hull (fraction of m_g; default 0.2).
    pub k1: Option<f64>,
    /// Added mass across the hull (default 0.92).
    pub k2: Option<f64>,
    /// RK4's largest step (s); `None`: the adaptive integrator.
    pub dt: Option<f64>,
    /// Surface cut-off depth (m; default 0.5).
    pub surface_depth: Option<f64>,
}

/// A model choice that cannot be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ChoiceError {
    /// A name that is no model.
    #[error("model `{0}`: expected steady or dynamic")]
    Unknown(String),
    /// A dynamic setting given with the steady model (the name of the setting).
    #[error("{0} is a setting of the dynamic model (choose the dynamic model)")]
    SteadySetting(&'static str),
    /// A setting out of range.
    #[error(transparent)]
    Invalid(#[from] FlightError),
}

impl SlocumFlight {
    /// The model called `name` with `settings` (every setting checked); a dynamic setting
    /// with the steady model is an error rather than ignored.
    pub fn choose(name: &str, settings: DynamicSettings) -> Result<Self, ChoiceError> {
        match name.trim() {
            "steady" => {
                let given = [
                    ("k1", settings.k1),
                    ("k2", settings.k2),
                    ("dt", settings.dt),
                    ("surface_depth", settings.surface_depth),
                ];
                match given.iter().find(|(_, v)| v.is_some()) {
                    Some((setting, _)) => Err(ChoiceError::SteadySetting(setting)),
                    None => Ok(Self::Steady),
                }
            }
            "dynamic" => {
                let d = DynamicSlocum::default();
                let m = DynamicSlocum {
                    added_mass: crate::dynamic::AddedMass {
                        k1: settings.k1.unwrap_or(d.added_mass.k1),
                        k2: settings.k2.unwrap_or(d.added_mass.k2),
                    },
                    integration: settings.dt.map_or(d.integration, |dt| crate::dynamic::Integration::Rk4 { dt }),
                    surface_depth_m: settings.surface_depth.unwrap_or(d.surface_depth_m),
                };
                Ok(Self::Dynamic(m.checked()?))
            }
            other => Err(ChoiceError::Unknown(other.to_string())),
        }
    }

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

    fn fly(
        &self,
        series: &Series<'_, FlightInput, FlightParams>,
        at: &[usize],
        wrt: &[FlightParam],
        per: Option<(FlightParam, usize)>,
        continuation: bool,
        each: impl FnMut(usize, SampleFlight),
    ) -> Result<(), FlightError> {
        match self {
            Self::Steady => SteadySlocum.fly(series, at, wrt, per, continuation, each),
            Self::Dynamic(m) => m.fly(series, at, wrt, per, continuation, each),
        }
    }

    fn has_continuation(&self) -> bool {
        match self {
            Self::Steady => SteadySlocum.has_continuation(),
            Self::Dynamic(m) => m.has_continuation(),
        }
    }
}
