//! The vehicle file of a Slocum (TOML) and the parameters an identification may estimate.
//!
//! ```toml
//! [vehicle]
//! mass = 70.1                # m_g, kg (everything that moves with the hull, battery included)
//! volume = 0.06972           # V_g at zero pressure and dV = 0, m^3
//! compressibility = 5e-10    # eps, 1/Pa
//! hull_length = 1.5          # l, m (reference length of the moment; Lamb's spheroid)
//! pitch_inertia = 11.4       # J, kg m^2, rigid body about the CB
//! gm = 0.0075                # z_G, m: the centre of gravity below the centre of buoyancy
//! # added_mass_axial, added_mass_normal (kg), added_pitch_inertia (kg m^2): optional; by
//! # default Lamb's prolate spheroid of the hull's length and volume, with rho V = m_g.
//! [battery]
//! mass = 9.0                 # m_b, kg
//! offset = -0.005            # x_b0, m: position at m_battpos = 0, forward of the balance point
//! min_m = -0.0381            # its travel: m_battpos x 0.0254 (m, forward positive); logged
//! max_m = 0.0381             # positions outside it are errors
//! [pump]
//! lever = 0.7                # x_p, m: where the pumped volume displaces water, forward of the CB
//! min_cc = -260.0            # the pump's range (cm^3): logged volumes outside it are errors
//! max_cc = 260.0
//! oil_density = 860.0        # rho_oil, kg/m^3 (optional, default 0: no oil shift)
//! oil_shift = 0.0            # d_oil, m: how far forward the pumped oil moves (optional)
//! [hydrodynamics]            # Merckelbach et al. (2019) lift and drag, gliderflight's defaults
//! cd0 = 0.15
//! ah = 3.8
//! # cd1 = 10.5               # optional: default a_w^2 / (pi e AR) + C_d1,hull
//! s = 0.1, ar = 7.0, sweep_deg = 43.0, oswald = 0.8, cd1_hull = 9.7   # optional
//! cm0 = 0.0                  # pitching moment about the CB: Q l (C_m0 + C_m_alpha alpha)
//! cm_alpha = -0.5
//! cmq = -1.0                 # damping, 1/2 rho U S l^2 C_mq q
//! ```
use crate::model::{FlightParam, FlightParams};
use myring_geometry::EquivalentSpheroid;
use serde::Deserialize;
use std::fmt;
use std::path::Path;
use std::str::FromStr;
use thiserror::Error;

/// The text of params/slocum-comet.toml.
const COMET: &str = include_str!("../../../../params/slocum-comet.toml");

/// Why a vehicle file cannot be used.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum VehicleError {
    /// The file cannot be read.
    #[error("{source_name}: cannot read: {message}")]
    Io {
        /// File name.
        source_name: String,
        /// The system's message.
        message: String,
    },
    /// Not TOML of the expected tables and keys.
    #[error("{source_name}: {message}")]
    Syntax {
        /// File name.
        source_name: String,
        /// The parser's message (line, key).
        message: String,
    },
    /// A value out of its range.
    #[error("{source_name}: [{table}] {key} = {value}: must be {range}")]
    Range {
        /// File name.
        source_name: String,
        /// Table.
        table: &'static str,
        /// Key.
        key: &'static str,
        /// The value.
        value: f64,
        /// The range.
        range: &'static str,
    },
    /// The hull's added masses cannot be worked out (a hull too stubby for Lamb's spheroid).
    #[error(
        "{source_name}: added masses from the hull: {message} (give added_mass_axial, added_mass_normal, added_pitch_inertia)"
    )]
    AddedMass {
        /// File name.
        source_name: String,
        /// Why.
        message: String,
    },
}

/// Where the added masses came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AddedSource {
    /// The vehicle file.
    File,
    /// Lamb's prolate spheroid of the hull's length and volume (myring-geometry).
    LambSpheroid,
}

/// Added masses of the hull in the vertical plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Added {
    /// Along the hull m_f1 (kg).
    pub axial: f64,
    /// Across the hull m_f3 (kg).
    pub normal: f64,
    /// Added pitch inertia J_f (kg m^2).
    pub pitch: f64,
    /// Their source.
    pub source: AddedSource,
}

/// A Slocum for the rigid-body model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlocumVehicle {
    /// Mass, volume, compressibility, lift and drag (the steady model's constants).
    pub flight: FlightParams,
    /// Hull length l (m).
    pub hull_length: f64,
    /// Rigid-body pitch inertia about the CB (kg m^2).
    pub pitch_inertia: f64,
    /// z_G: centre of gravity below the centre of buoyancy (m).
    pub gm: f64,
    /// Battery mass m_b (kg).
    pub battery_mass: f64,
    /// Battery position at m_battpos = 0, forward of the balance point (m).
    pub battery_offset: f64,
    /// Pump lever x_p (m forward of the CB).
    pub pump_lever: f64,
    /// Battery travel: the range of m_battpos x 0.0254 (m).
    pub battery_travel_m: (f64, f64),
    /// Pump range (cm^3).
    pub pump_range_cc: (f64, f64),
    /// Oil density (kg/m^3).
    pub oil_density: f64,
    /// Forward travel of the pumped oil (m).
    pub oil_shift: f64,
    /// C_m0 (-).
    pub cm0: f64,
    /// C_m_alpha (1/rad).
    pub cm_alpha: f64,
    /// C_mq (-).
    pub cmq: f64,
    /// Added masses.
    pub added: Added,
}

/// A parameter of the rigid-body model that an identification may estimate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum RigidParam {
    /// One of the steady model's fittable constants (C_d0, C_d1, a_h, m_g, V_g, eps).
    Flight(FlightParam),
    /// C_m0.
    Cm0,
    /// C_m_alpha.
    CmAlpha,
    /// C_mq.
    Cmq,
    /// z_G (GM).
    Gm,
    /// x_b0, the battery's lever at m_battpos = 0.
    BatteryOffset,
    /// x_p.
    PumpLever,
    /// J (rigid body).
    PitchInertia,
}

impl RigidParam {
    /// C_d0.
    pub const CD0: Self = Self::Flight(FlightParam::Cd0);
    /// m_g.
    pub const MG: Self = Self::Flight(FlightParam::Mg);
    /// Every parameter, in report order.
    pub const ALL: [RigidParam; 13] = [
        Self::CD0,
        Self::Flight(FlightParam::Cd1),
        Self::Flight(FlightParam::Ah),
        Self::MG,
        Self::Flight(FlightParam::Vg),
        Self::Flight(FlightParam::Epsilon),
        Self::Cm0,
        Self::CmAlpha,
        Self::Cmq,
        Self::Gm,
        Self::BatteryOffset,
        Self::PumpLever,
        Self::PitchInertia,
    ];
    /// What `glider identify --model slocum` estimates by default.
    pub const DEFAULT: [RigidParam; 6] = [Self::CD0, Self::MG, Self::Cm0, Self::CmAlpha, Self::BatteryOffset, Self::Gm];

    /// Its name on the command line and in reports.
    pub fn name(self) -> &'static str {
        match self {
            Self::Flight(f) => f.name(),
            Self::Cm0 => "cm0",
            Self::CmAlpha => "cm_alpha",
            Self::Cmq => "cmq",
            Self::Gm => "gm",
            Self::BatteryOffset => "battery_offset",
            Self::PumpLever => "pump_lever",
            Self::PitchInertia => "pitch_inertia",
        }
    }

    /// Its unit.
    pub fn unit(self) -> &'static str {
        match self {
            Self::Flight(FlightParam::Cd1) => "1/rad^2",
            Self::Flight(FlightParam::Ah) | Self::CmAlpha => "1/rad",
            Self::Flight(FlightParam::Mg) => "kg",
            Self::Flight(FlightParam::Vg) => "m^3",
            Self::Flight(FlightParam::Epsilon) => "1/Pa",
            Self::Flight(_) | Self::Cm0 | Self::Cmq => "-",
            Self::Gm | Self::BatteryOffset | Self::PumpLever => "m",
            Self::PitchInertia => "kg m^2",
        }
    }
}

impl fmt::Display for RigidParam {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// An unknown parameter name.
#[derive(Debug, Error, Clone, PartialEq, Eq)]
#[error(
    "unknown parameter `{0}` of the Slocum model (expected one of cd0, cd1, ah, mg, vg, epsilon, cm0, cm_alpha, cmq, gm, battery_offset, pump_lever, pitch_inertia)"
)]
pub struct UnknownRigidParam(pub String);

impl FromStr for RigidParam {
    type Err = UnknownRigidParam;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::ALL
            .into_iter()
            .find(|p| p.name().eq_ignore_ascii_case(s.trim()))
            .ok_or_else(|| UnknownRigidParam(s.trim().into()))
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct File {
    vehicle: VehicleTable,
    battery: BatteryTable,
    pump: PumpTable,
    hydrodynamics: HydroTable,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct VehicleTable {
    mass: f64,
    volume: f64,
    compressibility: Option<f64>,
    hull_length: f64,
    pitch_inertia: f64,
    gm: f64,
    added_mass_axial: Option<f64>,
    added_mass_normal: Option<f64>,
    added_pitch_inertia: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct BatteryTable {
    mass: f64,
    offset: f64,
    min_m: f64,
    max_m: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PumpTable {
    lever: f64,
    min_cc: f64,
    max_cc: f64,
    oil_density: Option<f64>,
    oil_shift: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct HydroTable {
    cd0: f64,
    ah: f64,
    cd1: Option<f64>,
    s: Option<f64>,
    ar: Option<f64>,
    sweep_deg: Option<f64>,
    oswald: Option<f64>,
    cd1_hull: Option<f64>,
    cm0: f64,
    cm_alpha: f64,
    cmq: f64,
}

impl SlocumVehicle {
    /// The comet Slocum of params/slocum-comet.toml (the shallow glider of the comet log).
    pub fn comet() -> Self {
        Self::from_toml_str(COMET, "params/slocum-comet.toml").expect("the shipped vehicle file is valid")
    }

    /// Reads a vehicle file.
    pub fn from_path(path: &Path) -> Result<Self, VehicleError> {
        let name = path.display().to_string();
        // Bounded as a log is (1 GiB, 1 MiB a line): a wrong path cannot fill the memory.
        let io = |e: std::io::Error| VehicleError::Io { source_name: name.clone(), message: e.to_string() };
        let mut text = String::new();
        std::io::Read::read_to_string(
            &mut crate::bounded::Bounded::new(std::fs::File::open(path).map_err(io)?),
            &mut text,
        )
        .map_err(io)?;
        Self::from_toml_str(&text, &name)
    }

    /// Parses and checks a vehicle file's text.
    pub fn from_toml_str(text: &str, source_name: &str) -> Result<Self, VehicleError> {
        let f: File = toml::from_str(text)
            .map_err(|e| VehicleError::Syntax { source_name: source_name.into(), message: e.to_string() })?;
        let range = |table: &'static str, key: &'static str, value: f64, ok: bool, range: &'static str| {
            if ok && value.is_finite() {
                Ok(value)
            } else {
                Err(VehicleError::Range { source_name: source_name.into(), table, key, value, range })
            }
        };
        let pos = |table, key, v: f64| range(table, key, v, v > 0.0, "> 0");
        let nonneg = |table, key, v: f64| range(table, key, v, v >= 0.0, ">= 0");
        let any = |table, key, v: f64| range(table, key, v, true, "finite");
        let (v, b, p, h) = (&f.vehicle, &f.battery, &f.pump, &f.hydrodynamics);
        let d = FlightParams::default();
        let flight = FlightParams {
            cd0: pos("hydrodynamics", "cd0", h.cd0)?,
            cd1: h.cd1.map(|x| nonneg("hydrodynamics", "cd1", x)).transpose()?,
            ah: nonneg("hydrodynamics", "ah", h.ah)?,
            mg: pos("vehicle", "mass", v.mass)?,
            vg: pos("vehicle", "volume", v.volume)?,
            epsilon: nonneg("vehicle", "compressibility", v.compressibility.unwrap_or(d.epsilon))?,
            s: pos("hydrodynamics", "s", h.s.unwrap_or(d.s))?,
            ar: pos("hydrodynamics", "ar", h.ar.unwrap_or(d.ar))?,
            sweep_deg: {
                let x = h.sweep_deg.unwrap_or(d.sweep_deg);
                range("hydrodynamics", "sweep_deg", x, (0.0..90.0).contains(&x), "in [0, 90) deg")?
            },
            oswald: pos("hydrodynamics", "oswald", h.oswald.unwrap_or(d.oswald))?,
            cd1_hull: nonneg("hydrodynamics", "cd1_hull", h.cd1_hull.unwrap_or(d.cd1_hull))?,
        };
        let hull_length = pos("vehicle", "hull_length", v.hull_length)?;
        let added = match (v.added_mass_axial, v.added_mass_normal, v.added_pitch_inertia) {
            (Some(a), Some(n), Some(j)) => Added {
                axial: nonneg("vehicle", "added_mass_axial", a)?,
                normal: nonneg("vehicle", "added_mass_normal", n)?,
                pitch: nonneg("vehicle", "added_pitch_inertia", j)?,
                source: AddedSource::File,
            },
            (None, None, None) => lamb(hull_length, flight.vg, flight.mg)
                .map_err(|message| VehicleError::AddedMass { source_name: source_name.into(), message })?,
            _ => {
                return Err(VehicleError::Syntax {
                    source_name: source_name.into(),
                    message: "[vehicle]: give all three of added_mass_axial, added_mass_normal, added_pitch_inertia, \
                              or none (then Lamb's spheroid of the hull)"
                        .into(),
                });
            }
        };
        let min = any("pump", "min_cc", p.min_cc)?;
        let max = range("pump", "max_cc", p.max_cc, p.max_cc > min, "> min_cc")?;
        let travel_min = range("battery", "min_m", b.min_m, b.min_m.abs() <= 1.0, "within 1 m")?;
        let travel_max =
            range("battery", "max_m", b.max_m, b.max_m > travel_min && b.max_m <= 1.0, "> min_m and at most 1 m")?;
        Ok(Self {
            flight,
            hull_length,
            pitch_inertia: pos("vehicle", "pitch_inertia", v.pitch_inertia)?,
            gm: pos("vehicle", "gm", v.gm)?,
            battery_mass: pos("battery", "mass", b.mass)?,
            battery_offset: range(
                "battery",
                "offset",
                b.offset,
                b.offset.abs() <= 1.0,
                "within 1 m of the balance point",
            )?,
            pump_lever: range("pump", "lever", p.lever, p.lever.abs() <= hull_length, "within the hull length")?,
            battery_travel_m: (travel_min, travel_max),
            pump_range_cc: (min, max),
            oil_density: nonneg("pump", "oil_density", p.oil_density.unwrap_or(0.0))?,
            oil_shift: range(
                "pump",
                "oil_shift",
                p.oil_shift.unwrap_or(0.0),
                p.oil_shift.unwrap_or(0.0).abs() <= hull_length,
                "within the hull length",
            )?,
            cm0: any("hydrodynamics", "cm0", h.cm0)?,
            cm_alpha: any("hydrodynamics", "cm_alpha", h.cm_alpha)?,
            cmq: range("hydrodynamics", "cmq", h.cmq, h.cmq <= 0.0, "<= 0 (damping)")?,
            added,
        })
    }

    /// The vehicle file of these values (it reads back to the same vehicle; added masses are
    /// written out, whatever their source).
    pub fn to_toml_string(&self) -> String {
        let f = &self.flight;
        let cd1 = f.cd1.map_or(String::new(), |c| format!("cd1 = {c:?}\n"));
        format!(
            "[vehicle]\nmass = {:?}\nvolume = {:?}\ncompressibility = {:?}\nhull_length = {:?}\npitch_inertia = {:?}\n\
             gm = {:?}\nadded_mass_axial = {:?}\nadded_mass_normal = {:?}\nadded_pitch_inertia = {:?}\n\n\
             [battery]\nmass = {:?}\noffset = {:?}\nmin_m = {:?}\nmax_m = {:?}\n\n\
             [pump]\nlever = {:?}\nmin_cc = {:?}\nmax_cc = {:?}\noil_density = {:?}\noil_shift = {:?}\n\n\
             [hydrodynamics]\ncd0 = {:?}\nah = {:?}\n{cd1}s = {:?}\nar = {:?}\nsweep_deg = {:?}\noswald = {:?}\n\
             cd1_hull = {:?}\ncm0 = {:?}\ncm_alpha = {:?}\ncmq = {:?}\n",
            f.mg,
            f.vg,
            f.epsilon,
            self.hull_length,
            self.pitch_inertia,
            self.gm,
            self.added.axial,
            self.added.normal,
            self.added.pitch,
            self.battery_mass,
            self.battery_offset,
            self.battery_travel_m.0,
            self.battery_travel_m.1,
            self.pump_lever,
            self.pump_range_cc.0,
            self.pump_range_cc.1,
            self.oil_density,
            self.oil_shift,
            f.cd0,
            f.ah,
            f.s,
            f.ar,
            f.sweep_deg,
            f.oswald,
            f.cd1_hull,
            self.cm0,
            self.cm_alpha,
            self.cmq,
        )
    }

    /// The value of a parameter.
    pub fn get(&self, q: RigidParam) -> f64 {
        match q {
            RigidParam::Flight(f) => self.flight.get(f),
            RigidParam::Cm0 => self.cm0,
            RigidParam::CmAlpha => self.cm_alpha,
            RigidParam::Cmq => self.cmq,
            RigidParam::Gm => self.gm,
            RigidParam::BatteryOffset => self.battery_offset,
            RigidParam::PumpLever => self.pump_lever,
            RigidParam::PitchInertia => self.pitch_inertia,
        }
    }

    /// Sets a parameter; `None` if the value is outside the parameter's physical range (the
    /// identification rejects such a trial step).
    pub fn with(&self, q: RigidParam, value: f64) -> Option<Self> {
        let mut v = *self;
        let ok = value.is_finite()
            && match q {
                RigidParam::Flight(f) => f.is_fittable() && v.flight.set(f, value).is_ok(),
                RigidParam::Gm | RigidParam::PitchInertia => value > 0.0,
                RigidParam::Cmq => value <= 0.0,
                RigidParam::Cm0 | RigidParam::CmAlpha => true,
                RigidParam::BatteryOffset => value.abs() <= 1.0,
                RigidParam::PumpLever => value.abs() <= self.hull_length,
            };
        if !ok {
            return None;
        }
        match q {
            RigidParam::Flight(_) => {}
            RigidParam::Cm0 => v.cm0 = value,
            RigidParam::CmAlpha => v.cm_alpha = value,
            RigidParam::Cmq => v.cmq = value,
            RigidParam::Gm => v.gm = value,
            RigidParam::BatteryOffset => v.battery_offset = value,
            RigidParam::PumpLever => v.pump_lever = value,
            RigidParam::PitchInertia => v.pitch_inertia = value,
        }
        Some(v)
    }
}

/// Lamb's added masses of the prolate spheroid of the hull's length and volume, with the
/// displaced mass rho V = m_g (a glider is ballasted to neutral).
fn lamb(length: f64, volume: f64, mass: f64) -> Result<Added, String> {
    let s = EquivalentSpheroid::new(length, volume).map_err(|e| e.to_string())?;
    let k = s.coefficients;
    Ok(Added {
        axial: k.k1 * mass,
        normal: k.k2 * mass,
        pitch: k.k_prime * mass * (s.semi_major.powi(2) + s.semi_minor.powi(2)) / 5.0,
        source: AddedSource::LambSpheroid,
    })
}
