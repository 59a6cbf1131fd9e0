//! A calibration as a file: the `[flight_model]` TOML section that `glider flight-fit
//! --toml-out` writes beside the `[hydrodynamics]` K form, and that `glider flight-model
//! --params` reads back to apply the calibration to another log. Every constant of the model is
//! in it (no default is assumed on reading), with the reference density, the depth window and
//! the model (`model = "steady"`, or `"dynamic"` with its `k1`, `k2`, `surface_depth_m` and,
//! for RK4, `dt_s`; a file without `model` is the steady model).
use super::model::{FlightParam, FlightParams};
use crate::SlocumFlight;
use crate::dynamic::{AddedMass, DynamicSlocum, Integration};
use serde::Deserialize;
use std::fmt::Write;
use thiserror::Error;

/// Why a calibration file cannot be used.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum CalibrationError {
    /// Not TOML, no `[flight_model]` section, a missing or unknown key, or a wrong type.
    #[error("{source_name}: {message}")]
    Parse {
        /// File name.
        source_name: String,
        /// The TOML reader's message (it names the line and the key).
        message: String,
    },
    /// A value outside its range.
    #[error("{source_name}: [flight_model] {key} = {value}: must be {range}")]
    Range {
        /// File name.
        source_name: String,
        /// The key.
        key: &'static str,
        /// The value.
        value: f64,
        /// The valid range.
        range: &'static str,
    },
}

/// The constants of a calibration and the settings the observed dh/dt needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Calibration {
    /// Every constant of the model.
    pub params: FlightParams,
    /// Density converting pressure into depth rate (kg/m^3).
    pub rho0: f64,
    /// Depth window of the fit (m) (pressure in dbar as metres).
    pub min_depth: f64,
    /// Deep end of the window (m).
    pub max_depth: f64,
    /// The model the constants were fitted with.
    pub model: SlocumFlight,
}

#[derive(Deserialize)]
struct File {
    flight_model: Option<Section>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Section {
    cd0: f64,
    cd1: Option<f64>,
    ah: f64,
    mg: f64,
    vg: f64,
    epsilon: f64,
    s: f64,
    ar: f64,
    sweep_deg: f64,
    oswald: f64,
    cd1_hull: f64,
    rho0: f64,
    min_depth_m: f64,
    max_depth_m: f64,
    model: Option<String>,
    k1: Option<f64>,
    k2: Option<f64>,
    surface_depth_m: Option<f64>,
    dt_s: Option<f64>,
}

impl Calibration {
    /// The `[flight_model]` section (shortest round-trip decimals, so reading it back gives the
    /// same doubles). `cd1` is written only when it was set; otherwise the parameterisation
    /// from `ar`, `sweep_deg`, `oswald` and `cd1_hull` applies, as in the fit.
    pub fn to_toml_section(&self) -> String {
        let p = &self.params;
        let mut s =
            String::from("# The steady-state flight model's constants (read by `glider flight-model --params`).\n");
        let _ = writeln!(s, "[flight_model]");
        let _ = writeln!(s, "cd0 = {:?}", p.cd0);
        match p.cd1 {
            Some(c) => {
                let _ = writeln!(s, "cd1 = {c:?}");
            }
            None => {
                let _ = writeln!(s, "# cd1 not set: a_w^2 / (pi oswald ar) + cd1_hull = {:?}", p.cd1_value());
            }
        }
        for (key, v) in [
            ("ah", p.ah),
            ("mg", p.mg),
            ("vg", p.vg),
            ("epsilon", p.epsilon),
            ("s", p.s),
            ("ar", p.ar),
            ("sweep_deg", p.sweep_deg),
            ("oswald", p.oswald),
            ("cd1_hull", p.cd1_hull),
            ("rho0", self.rho0),
            ("min_depth_m", self.min_depth),
            ("max_depth_m", self.max_depth),
        ] {
            let _ = writeln!(s, "{key} = {v:?}");
        }
        let _ = writeln!(s, "model = \"{}\"", self.model.name());
        if let SlocumFlight::Dynamic(m) = &self.model {
            let _ = writeln!(s, "k1 = {:?}\nk2 = {:?}", m.added_mass.k1, m.added_mass.k2);
            let _ = writeln!(s, "surface_depth_m = {:?}", m.surface_depth_m);
            match m.integration {
                Integration::Rk4 { dt } => {
                    let _ = writeln!(s, "dt_s = {dt:?}");
                }
                Integration::Adaptive { .. } => {
                    let _ = writeln!(s, "# no dt_s: the adaptive integrator");
                }
            }
        }
        s
    }

    /// Reads the `[flight_model]` section of `text` (other sections are ignored) and checks
    /// every value's range; `source_name` names the file in errors.
    pub fn from_toml_str(text: &str, source_name: &str) -> Result<Self, CalibrationError> {
        let parse = |message: String| CalibrationError::Parse { source_name: source_name.to_string(), message };
        let file: File = toml::from_str(text).map_err(|e| parse(e.to_string().trim().replace('\n', " ")))?;
        let f = file
            .flight_model
            .ok_or_else(|| parse("no [flight_model] section (written by flight-fit --toml-out)".into()))?;
        let range = |key: &'static str, value: f64, range: &'static str| CalibrationError::Range {
            source_name: source_name.to_string(),
            key,
            value,
            range,
        };
        let mut params = FlightParams::default();
        let mut set = |q: FlightParam, key: &'static str, v: f64| {
            params.set(q, v).map_err(|_| {
                let r = match q {
                    FlightParam::Cd1 | FlightParam::Ah | FlightParam::Epsilon => ">= 0 and finite",
                    FlightParam::Sweep => "in [0, 90) deg",
                    _ => "> 0 and finite",
                };
                range(key, v, r)
            })
        };
        set(FlightParam::Cd0, "cd0", f.cd0)?;
        set(FlightParam::Ah, "ah", f.ah)?;
        set(FlightParam::Mg, "mg", f.mg)?;
        set(FlightParam::Vg, "vg", f.vg)?;
        set(FlightParam::Epsilon, "epsilon", f.epsilon)?;
        set(FlightParam::S, "s", f.s)?;
        set(FlightParam::Ar, "ar", f.ar)?;
        set(FlightParam::Sweep, "sweep_deg", f.sweep_deg)?;
        if let Some(c) = f.cd1 {
            set(FlightParam::Cd1, "cd1", c)?;
        }
        if !(f.oswald.is_finite() && f.oswald > 0.0) {
            return Err(range("oswald", f.oswald, "> 0 and finite"));
        }
        if !(f.cd1_hull.is_finite() && f.cd1_hull >= 0.0) {
            return Err(range("cd1_hull", f.cd1_hull, ">= 0 and finite"));
        }
        (params.oswald, params.cd1_hull) = (f.oswald, f.cd1_hull);
        if !(f.rho0.is_finite() && f.rho0 > 0.0) {
            return Err(range("rho0", f.rho0, "> 0 kg/m^3 and finite"));
        }
        if !(f.min_depth_m.is_finite() && f.max_depth_m.is_finite() && f.min_depth_m < f.max_depth_m) {
            return Err(range("max_depth_m", f.max_depth_m, "finite and above min_depth_m"));
        }
        let dynamic_keys = [("k1", f.k1), ("k2", f.k2), ("surface_depth_m", f.surface_depth_m), ("dt_s", f.dt_s)];
        let model = match f.model.as_deref().unwrap_or("steady") {
            "steady" => {
                if let Some((key, _)) = dynamic_keys.iter().find(|(_, v)| v.is_some()) {
                    return Err(parse(format!("[flight_model] {key} is a key of model = \"dynamic\"")));
                }
                SlocumFlight::Steady
            }
            "dynamic" => {
                let need = |key: &str, v: Option<f64>| {
                    v.ok_or_else(|| parse(format!("[flight_model] model = \"dynamic\" needs `{key}`")))
                };
                let m = DynamicSlocum {
                    added_mass: AddedMass { k1: need("k1", f.k1)?, k2: need("k2", f.k2)? },
                    integration: f.dt_s.map_or(Integration::default(), |dt| Integration::Rk4 { dt }),
                    surface_depth_m: need("surface_depth_m", f.surface_depth_m)?,
                };
                SlocumFlight::Dynamic(m.checked().map_err(|e| parse(format!("[flight_model] {e}")))?)
            }
            other => {
                return Err(parse(format!("[flight_model] model = \"{other}\": expected \"steady\" or \"dynamic\"")));
            }
        };
        Ok(Self { params, rho0: f.rho0, min_depth: f.min_depth_m, max_depth: f.max_depth_m, model })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_section_reads_back_to_the_same_doubles() {
        for cd1 in [None, Some(10.5)] {
            let params =
                FlightParams { cd0: 0.1 + 0.2, cd1, mg: 70.10280387, vg: 70.0 / 1004.0, ..FlightParams::default() };
            let dynamic = DynamicSlocum { surface_depth_m: 0.1 + 0.2, ..DynamicSlocum::default() };
            let rk4 = DynamicSlocum { integration: Integration::Rk4 { dt: 0.25 }, ..dynamic };
            for model in [SlocumFlight::Steady, SlocumFlight::Dynamic(dynamic), SlocumFlight::Dynamic(rk4)] {
                let c = Calibration { params, rho0: 1004.0, min_depth: 10.0, max_depth: 35.0, model };
                let text = format!("[hydrodynamics]\nk_l = 1.0\n\n{}", c.to_toml_section());
                assert_eq!(Calibration::from_toml_str(&text, "c.toml").unwrap(), c);
            }
        }
    }

    #[test]
    fn bad_sections_name_the_key() {
        let model = SlocumFlight::Steady;
        let c = Calibration { params: FlightParams::default(), rho0: 1004.0, min_depth: 10.0, max_depth: 35.0, model };
        let text = c.to_toml_section().replace("mg = 70.0", "mg = -1.0");
        let e = Calibration::from_toml_str(&text, "c.toml").unwrap_err().to_string();
        assert_eq!(e, "c.toml: [flight_model] mg = -1: must be > 0 and finite");
        let e = Calibration::from_toml_str("[hydrodynamics]\n", "h.toml").unwrap_err().to_string();
        assert!(e.contains("h.toml: no [flight_model] section"), "{e}");
        let text = c.to_toml_section().replace("ah = 3.8\n", "");
        let e = Calibration::from_toml_str(&text, "c.toml").unwrap_err().to_string();
        assert!(e.contains("missing field `ah`"), "{e}");
        // A file without `model` (written before the key existed) is the steady model.
        let text = c.to_toml_section().replace("model = \"steady\"\n", "");
        assert_eq!(Calibration::from_toml_str(&text, "c.toml").unwrap().model, SlocumFlight::Steady);
        for (text, expected) in [
            (c.to_toml_section().replace("model = \"steady\"", "model = \"fast\""), "model = \"fast\": expected"),
            (c.to_toml_section() + "k1 = 0.2\n", "k1 is a key of model = \"dynamic\""),
            (
                c.to_toml_section().replace("\"steady\"", "\"dynamic\"") + "k1 = 0.2\nsurface_depth_m = 0.5\n",
                "needs `k2`",
            ),
            (
                c.to_toml_section().replace("\"steady\"", "\"dynamic\"")
                    + "k1 = -0.2\nk2 = 0.9\nsurface_depth_m = 0.5\n",
                "k1 = -0.2: must be >= 0",
            ),
        ] {
            let e = Calibration::from_toml_str(&text, "c.toml").unwrap_err().to_string();
            assert!(e.starts_with("c.toml: ") && e.contains(expected), "{e}");
        }
    }
}
