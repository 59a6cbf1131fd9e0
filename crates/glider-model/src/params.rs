//! Vehicle parameters and the vehicle TOML file (`[vehicle]`, `[hydrodynamics]`, `[ballast]`).
//!
//! Unknown keys are rejected, and every value is checked against its physical range; the error
//! names the file, the key, the value and the range. [`Vehicle`], the `[vehicle]` section, has a
//! file of its own and is re-exported here.
use crate::error::check;
use crate::six_dof::SixDofSection;
use crate::{ModelError, Parameter, QuadraticHydro};
use ballast_actuator::TwinEngines;
use serde::{Deserialize, Serialize};
use std::path::Path;

pub use crate::vehicle::Vehicle;

/// Checks the quadratic coefficients: all finite, K_L > 0, K_D0 > 0, K_D >= 0, K_Omega2 <= 0.
///
/// K_M is not restricted: K_M > 0 is a statically unstable hull, which is physically possible.
/// K_Omega2 > 0 is not: the moment K_Omega2 Omega2 then accelerates the pitch rate it comes from
/// (the pitch equation reads J Omega2' = ... + K_Omega2 Omega2), anti-damping that makes the
/// glider diverge.
pub fn validate_hydro(h: &QuadraticHydro, file: &str) -> Result<(), ModelError> {
    for (field, value) in [
        ("hydrodynamics.k_l0", h.k_l0),
        ("hydrodynamics.k_m0", h.k_m0),
        ("hydrodynamics.k_m", h.k_m),
        ("hydrodynamics.k_omega2", h.k_omega2),
    ] {
        check(file, field, value, true, "must be finite")?;
    }
    check(file, "hydrodynamics.k_l", h.k_l, h.k_l > 0.0, "must be > 0 (lift grows with the angle of attack)")?;
    check(file, "hydrodynamics.k_d0", h.k_d0, h.k_d0 > 0.0, "must be > 0 (drag at zero lift)")?;
    check(file, "hydrodynamics.k_d", h.k_d, h.k_d >= 0.0, "must be >= 0")?;
    check(
        file,
        "hydrodynamics.k_omega2",
        h.k_omega2,
        h.k_omega2 <= 0.0,
        "must be <= 0 (rotational damping: the moment K_Omega2 Omega2 must oppose the pitch rate; a positive value feeds it and the glider diverges)",
    )
}

/// The `[ballast]` section: twin buoyancy engines (report Fig. 5).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BallastSection {
    /// Fore engine position r_bf (m).
    pub fore_position: f64,
    /// Aft engine position r_ba (m).
    pub aft_position: f64,
    /// Capacity of each engine (kg).
    pub capacity: f64,
}

/// The whole vehicle file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleFile {
    /// `[vehicle]`.
    pub vehicle: Vehicle,
    /// `[hydrodynamics]`.
    pub hydrodynamics: QuadraticHydro,
    /// `[ballast]`, optional.
    pub ballast: Option<BallastSection>,
    /// `[six_dof]`, optional: lateral properties of the 6-DOF model (defaults when absent,
    /// see [`crate::six_dof::SixDofSection`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub six_dof: Option<SixDofSection>,
    /// `[std_error]`, optional: the standard errors of the coefficients as estimated by the
    /// identification that wrote the file (`glider identify --out-params`), by parameter name
    /// (`k_l = 0.77`). The model does not use them; `glider design --prior` reads them as the
    /// prior's standard deviations around the file's values.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub std_error: Option<std::collections::BTreeMap<String, f64>>,
    /// Where it was read from (for messages).
    #[serde(skip)]
    pub source: String,
}

impl VehicleFile {
    /// Parses and validates TOML text; `source` names the file in errors.
    pub fn from_toml_str(text: &str, source: &str) -> Result<Self, ModelError> {
        let mut file: VehicleFile = toml::from_str(text)
            .map_err(|e| ModelError::Parse { file: source.to_string(), message: toml_message(&e, text) })?;
        file.source = source.to_string();
        file.vehicle.validate(source)?;
        validate_hydro(&file.hydrodynamics, source)?;
        file.engines()?;
        if let Some(s) = &file.six_dof {
            s.validate(source)?;
        }
        for (name, &sd) in file.std_error.iter().flatten() {
            let bad = |reason: &str| ModelError::Parse {
                file: source.to_string(),
                message: format!("std_error.{name} = {sd}: {reason}"),
            };
            if name.parse::<Parameter>().is_err() {
                return Err(bad(
                    "not a parameter name (k_l0, k_l, k_d0, k_d, k_m0, k_m, k_omega2, pitch_inertia, ...)",
                ));
            }
            if !(sd.is_finite() && sd >= 0.0) {
                return Err(bad("a standard error must be finite and >= 0"));
            }
        }
        Ok(file)
    }

    /// Reads and validates a vehicle file.
    pub fn from_path(path: &Path) -> Result<Self, ModelError> {
        let source = path.display().to_string();
        let text = ballast_actuator::read_text(path)
            .map_err(|e| ModelError::Io { file: source.clone(), message: e.to_string() })?;
        Self::from_toml_str(&text, &source)
    }

    /// The report's glider with its engines at +-0.5 m (docs/model.md, "The report's numbers").
    pub fn report() -> Self {
        Self {
            vehicle: Vehicle::report(),
            hydrodynamics: QuadraticHydro::report(),
            ballast: Some(BallastSection { fore_position: 0.5, aft_position: -0.5, capacity: 1.0 }),
            six_dof: None,
            std_error: None,
            source: "<report glider>".into(),
        }
    }

    /// The twin engines, if the file has `[ballast]` (validated).
    pub fn engines(&self) -> Result<Option<TwinEngines>, ModelError> {
        let Some(b) = self.ballast else { return Ok(None) };
        let engines = TwinEngines::new(b.fore_position, b.aft_position, b.capacity).map_err(|e| match e {
            ballast_actuator::ActuatorError::Engine { field, value, reason } => ModelError::Invalid {
                file: self.source.clone(),
                field: match field {
                    "fore_position" => "ballast.fore_position",
                    "aft_position" => "ballast.aft_position",
                    _ => "ballast.capacity",
                },
                value,
                range: reason,
            },
            other => ModelError::Parse { file: self.source.clone(), message: other.to_string() },
        })?;
        let neutral = self.vehicle.neutral_ballast();
        if neutral > 2.0 * b.capacity {
            return Err(ModelError::Invalid {
                file: self.source.clone(),
                field: "ballast.capacity",
                value: b.capacity,
                range: format!(
                    "two engines must hold the neutral ballast m - m_h - mbar = {neutral} kg: capacity >= {}",
                    neutral / 2.0
                ),
            });
        }
        Ok(Some(engines))
    }

    /// The twin engines, or an error saying the operation needs them.
    pub fn require_engines(&self) -> Result<TwinEngines, ModelError> {
        self.engines()?.ok_or_else(|| ModelError::NoBallast { file: self.source.clone() })
    }

    /// The file as TOML text.
    pub fn to_toml_string(&self) -> String {
        toml::to_string(self).expect("a vehicle file always serialises")
    }
}

/// A TOML error as one readable line: `line L, column C: what is wrong (at `the line`)`, in
/// place of the parser's multi-line snippet with carets.
pub fn toml_message(e: &toml::de::Error, text: &str) -> String {
    let message = e.message().lines().map(str::trim).filter(|l| !l.is_empty()).collect::<Vec<_>>().join("; ");
    let Some(span) = e.span() else { return message };
    let start = span.start.min(text.len());
    let before = &text[..start];
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let column = text[line_start..start].chars().count() + 1;
    let source_line = text[line_start..].lines().next().unwrap_or("").trim();
    if source_line.is_empty() {
        format!("line {line}, column {column}: {message}")
    } else {
        format!("line {line}, column {column}: {message} (at `{source_line}`)")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const REPORT: &str = include_str!("../../../params/report-glider.toml");

    /// `[std_error]`: read back as written, and a wrong name or a negative value is refused
    /// with the key.
    #[test]
    fn std_error_section_round_trips_and_is_checked() {
        let mut f = VehicleFile::report();
        f.std_error = Some([("k_l".to_string(), 0.77), ("k_d".to_string(), 0.74)].into_iter().collect());
        let text = f.to_toml_string();
        let back = VehicleFile::from_toml_str(&text, "fit.toml").unwrap();
        assert_eq!(back.std_error, f.std_error);
        for (bad, want) in
            [("k_q = 1.0", "std_error.k_q = 1: not a parameter name"), ("k_l = -1.0", "must be finite and >= 0")]
        {
            let t = text.replace("k_l = 0.77", bad);
            let e = VehicleFile::from_toml_str(&t, "fit.toml").unwrap_err().to_string();
            assert!(e.contains("fit.toml") && e.contains(want), "{e}");
        }
    }

    #[test]
    fn shipped_file_is_the_report_glider() {
        let f = VehicleFile::from_toml_str(REPORT, "report-glider.toml").unwrap();
        assert_eq!(f.vehicle, Vehicle::report());
        assert_eq!(f.hydrodynamics, QuadraticHydro::report());
        assert_eq!(f.ballast, VehicleFile::report().ballast);
    }

    fn err(text: &str) -> String {
        VehicleFile::from_toml_str(text, "v.toml").unwrap_err().to_string()
    }

    #[test]
    fn bad_files_name_the_field_value_and_range() {
        let e = err(&REPORT.replace("pitch_inertia = 12.0", "pitch_inertia = -1.0"));
        assert!(
            e.contains("v.toml") && e.contains("vehicle.pitch_inertia") && e.contains("-1") && e.contains("> 0"),
            "{e}"
        );
        let e = err(&REPORT.replace("pitch_inertia = 12.0", "pitch_inertia = 12.0\npitch_inertai = 3.0"));
        assert!(e.contains("pitch_inertai"), "{e}");
        let e = err(&REPORT.replace("aft_position = -0.5", "aft_position = 0.5"));
        assert!(e.contains("ballast.aft_position"), "{e}");
        let e = err(&REPORT.replace("k_d0 = 2.15", "k_d0 = 0.0"));
        assert!(e.contains("hydrodynamics.k_d0"), "{e}");
        let e = err(&REPORT.replace("hull_mass = 40.0", "hull_mass = 45.0"));
        assert!(e.contains("vehicle.displaced_mass"), "{e}");
        let e = err(&REPORT.replace("capacity = 1.0", "capacity = 0.4"));
        assert!(e.contains("ballast.capacity"), "{e}");
        let e = err(&REPORT.replace("hull_mass = 40.0", "hull_mass = \"heavy\""));
        assert!(e.contains("hull_mass"), "{e}");
        let e = err(&REPORT.replace("[hydrodynamics]", "[hydro]"));
        assert!(e.contains("v.toml"), "{e}");
    }

    /// A positive K_Omega2 is anti-damping and refused with the reason; zero and negative values
    /// pass, and so does a positive K_M (a statically unstable hull).
    #[test]
    fn rotational_damping_must_not_feed_the_pitch_rate() {
        assert!(REPORT.contains("k_omega2 = 0.0"));
        let e = err(&REPORT.replace("k_omega2 = 0.0", "k_omega2 = 0.5"));
        assert!(
            e.contains("v.toml")
                && e.contains("hydrodynamics.k_omega2 = 0.5")
                && e.contains("must be <= 0")
                && e.contains("diverges"),
            "{e}"
        );
        for ok in ["k_omega2 = -3.0", "k_omega2 = 0.0", "k_omega2 = -0.0"] {
            VehicleFile::from_toml_str(&REPORT.replace("k_omega2 = 0.0", ok), "v.toml").unwrap();
        }
        let f = VehicleFile::from_toml_str(&REPORT.replace("k_m = -100.0", "k_m = 40.0"), "v.toml").unwrap();
        assert_eq!(f.hydrodynamics.k_m, 40.0);
    }

    /// Too little displacement for the hull and the movable mass: the reason is that the glider
    /// would be heavy even with no ballast.
    #[test]
    fn too_little_displacement_says_why() {
        let e = err(&REPORT.replace("hull_mass = 40.0", "hull_mass = 45.0"));
        assert!(
            e.contains("vehicle.displaced_mass = 50")
                && e.contains("at least hull_mass + movable_mass = 54 kg")
                && e.contains("heavier than the water it displaces even with no ballast"),
            "{e}"
        );
        assert!(!e.contains("lighter hull"), "{e}");
    }

    #[test]
    fn ballast_is_optional_and_gravity_defaults() {
        let text: String = REPORT.split("[ballast]").next().unwrap().replace("gravity = 9.81", "");
        let f = VehicleFile::from_toml_str(&text, "v.toml").unwrap();
        assert!(f.ballast.is_none());
        assert_eq!(f.vehicle.gravity, 9.81);
        assert!(f.require_engines().unwrap_err().to_string().contains("[ballast]"));
    }
}
