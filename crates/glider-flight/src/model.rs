//! The steady-state flight model of Merckelbach et al. (2019), section 2, as gliderflight 1.2.1
//! implements it: buoyancy with compressibility, lift and drag with the wing/hull
//! parameterisation, the steady angle of attack by a bracketed Newton root solve per sample,
//! and the speed and vertical speed that follow, with their exact parameter derivatives.
//!
//! ```text
//! F_B - F_g = g (rho (V_g (1 - eps p) + dV) - m_g)
//! a_w = 2 pi AR / (2 + sqrt(AR^2 (1 + tan^2 Omega) + 4)),   C_d1 = a_w^2 / (pi e AR) + C_d1,hull
//! C_d0 + C_d1 alpha^2 = (a_h + a_w) alpha tan(theta + alpha)          (steady angle of attack)
//! U^2 = 2 (F_B - F_g) sin(theta + alpha) / (rho S (C_d0 + C_d1 alpha^2)),   w = U sin(theta + alpha)
//! ```
//!
//! Sign conventions (gliderflight's): pitch theta < 0 in dives, alpha has the sign of theta, w is
//! positive up. Where the buoyancy has the wrong sign for the pitch (U^2 < 0) there is no steady
//! flight and, as in gliderflight, U = w = 0.
use super::FlightError;
use std::f64::consts::{FRAC_PI_2, PI};
use std::fmt;
use std::str::FromStr;

/// Gravitational acceleration g used by gliderflight (m/s^2).
pub const G: f64 = 9.81;

/// A named constant of the flight model: the six fittable ones and the wing constants.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum FlightParam {
    /// Parasite (zero-lift) drag coefficient C_d0 (-).
    Cd0,
    /// Induced drag coefficient C_d1 (1/rad^2).
    Cd1,
    /// Hull lift-slope coefficient a_h (1/rad).
    Ah,
    /// Glider mass m_g (kg).
    Mg,
    /// Glider volume V_g at zero pressure (m^3).
    Vg,
    /// Hull compressibility epsilon (1/Pa).
    Epsilon,
    /// Reference (wing) area S (m^2) (not fittable).
    S,
    /// Wing aspect ratio AR (-) (not fittable).
    Ar,
    /// Wing sweep angle Omega (deg) (not fittable).
    Sweep,
}

impl FlightParam {
    /// The six parameters a calibration may fit, in this order.
    pub const FITTABLE: [FlightParam; 6] = [Self::Cd0, Self::Cd1, Self::Ah, Self::Mg, Self::Vg, Self::Epsilon];

    /// The command-line name (`cd0`, `cd1`, `ah`, `mg`, `vg`, `epsilon`, `s`, `ar`, `sweep`).
    pub fn name(self) -> &'static str {
        match self {
            Self::Cd0 => "cd0",
            Self::Cd1 => "cd1",
            Self::Ah => "ah",
            Self::Mg => "mg",
            Self::Vg => "vg",
            Self::Epsilon => "epsilon",
            Self::S => "s",
            Self::Ar => "ar",
            Self::Sweep => "sweep",
        }
    }

    /// Whether a calibration may fit it.
    pub fn is_fittable(self) -> bool {
        Self::FITTABLE.contains(&self)
    }
}

impl fmt::Display for FlightParam {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for FlightParam {
    type Err = FlightError;
    fn from_str(s: &str) -> Result<Self, FlightError> {
        let all = [Self::Cd0, Self::Cd1, Self::Ah, Self::Mg, Self::Vg, Self::Epsilon, Self::S, Self::Ar, Self::Sweep];
        all.into_iter()
            .find(|p| p.name().eq_ignore_ascii_case(s.trim()))
            .ok_or_else(|| FlightError::UnknownParameter { name: s.trim().to_string() })
    }
}

/// The constants of the steady-state model. [`FlightParams::default`] holds gliderflight
/// 1.2.1's defaults (AR = 7, Omega = 43 deg, S = 0.1 m^2, a_h = 3.8, e = 0.8,
/// C_d1,hull = 9.7, eps = 5e-10 1/Pa, C_d1 parameterised) and the starting values of the
/// published comet fit for the rest (C_d0 = 0.15, m_g = 70 kg, V_g = 70/1004 m^3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlightParams {
    /// Parasite drag coefficient C_d0 (-).
    pub cd0: f64,
    /// Induced drag coefficient C_d1 (1/rad^2); `None`: the parameterisation
    /// a_w^2 / (pi e AR) + C_d1,hull.
    pub cd1: Option<f64>,
    /// Hull lift slope a_h (1/rad).
    pub ah: f64,
    /// Glider mass m_g (kg).
    pub mg: f64,
    /// Glider volume V_g (m^3).
    pub vg: f64,
    /// Compressibility epsilon (1/Pa).
    pub epsilon: f64,
    /// Reference area S (m^2).
    pub s: f64,
    /// Wing aspect ratio AR (-).
    pub ar: f64,
    /// Wing sweep Omega (deg).
    pub sweep_deg: f64,
    /// Oswald efficiency factor e (-).
    pub oswald: f64,
    /// Hull induced-drag coefficient C_d1,hull (1/rad^2).
    pub cd1_hull: f64,
}

impl Default for FlightParams {
    fn default() -> Self {
        Self {
            cd0: 0.15,
            cd1: None,
            ah: 3.8,
            mg: 70.0,
            vg: 70.0 / 1004.0,
            epsilon: 5e-10,
            s: 0.1,
            ar: 7.0,
            sweep_deg: 43.0,
            oswald: 0.8,
            cd1_hull: 9.7,
        }
    }
}

impl FlightParams {
    /// Wing lift slope a_w = 2 pi AR / (2 + sqrt(AR^2 (1 + tan^2 Omega) + 4)) (1/rad).
    pub fn a_w(&self) -> f64 {
        let t = self.sweep_deg.to_radians().tan();
        2.0 * PI * self.ar / (2.0 + (self.ar * self.ar * (1.0 + t * t) + 4.0).sqrt())
    }

    /// C_d1: the set value, or the parameterisation a_w^2 / (pi e AR) + C_d1,hull.
    pub fn cd1_value(&self) -> f64 {
        self.cd1.unwrap_or_else(|| self.a_w().powi(2) / (PI * self.oswald * self.ar) + self.cd1_hull)
    }

    /// The value of a named parameter (C_d1 as [`cd1_value`](Self::cd1_value)).
    pub fn get(&self, p: FlightParam) -> f64 {
        match p {
            FlightParam::Cd0 => self.cd0,
            FlightParam::Cd1 => self.cd1_value(),
            FlightParam::Ah => self.ah,
            FlightParam::Mg => self.mg,
            FlightParam::Vg => self.vg,
            FlightParam::Epsilon => self.epsilon,
            FlightParam::S => self.s,
            FlightParam::Ar => self.ar,
            FlightParam::Sweep => self.sweep_deg,
        }
    }

    /// Sets a named parameter after checking its range (setting C_d1 fixes it).
    pub fn set(&mut self, p: FlightParam, value: f64) -> Result<(), FlightError> {
        let (ok, range) = match p {
            FlightParam::Cd0 => (value > 0.0, "> 0"),
            FlightParam::Cd1 | FlightParam::Ah | FlightParam::Epsilon => (value >= 0.0, ">= 0"),
            FlightParam::Mg | FlightParam::Vg | FlightParam::S | FlightParam::Ar => (value > 0.0, "> 0"),
            FlightParam::Sweep => ((0.0..90.0).contains(&value), "in [0, 90) deg"),
        };
        if !(ok && value.is_finite()) {
            return Err(FlightError::InvalidValue { name: p.name(), value, range });
        }
        match p {
            FlightParam::Cd0 => self.cd0 = value,
            FlightParam::Cd1 => self.cd1 = Some(value),
            FlightParam::Ah => self.ah = value,
            FlightParam::Mg => self.mg = value,
            FlightParam::Vg => self.vg = value,
            FlightParam::Epsilon => self.epsilon = value,
            FlightParam::S => self.s = value,
            FlightParam::Ar => self.ar = value,
            FlightParam::Sweep => self.sweep_deg = value,
        }
        Ok(())
    }
}

/// The measured inputs of one sample in SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlightInput {
    /// Pitch theta (rad), negative nose down, |theta| < pi/2.
    pub pitch: f64,
    /// In-situ density rho (kg/m^3).
    pub rho: f64,
    /// Pressure p (Pa).
    pub pressure_pa: f64,
    /// Buoyancy change dV (m^3).
    pub dv_m3: f64,
}

/// The steady flight of one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteadyFlight {
    /// Angle of attack alpha (rad) (sign of the pitch).
    pub alpha: f64,
    /// Speed through water U (m/s) (0 where there is no steady flight).
    pub speed: f64,
    /// Vertical speed w = U sin(theta + alpha) (m/s), positive up.
    pub w: f64,
    /// Whether the buoyancy allows steady flight at this pitch (U^2 >= 0).
    pub flies: bool,
}

/// Relative tolerance of the angle-of-attack root (on the bracket width).
const ALPHA_TOL: f64 = 1e-14;

/// The positive root a of G(a) = (C_d0 + C_d1 a^2) cos(t + a) - A a sin(t + a) on
/// [0, pi/2 - t] for |pitch| t in [0, pi/2): G(0) = C_d0 cos t > 0 and G(pi/2 - t) < 0 bracket
/// it (G is the steady-alpha equation multiplied by cos(t + a), so it has no pole). Newton steps
/// that leave the shrinking bracket are replaced by bisection (Press et al., *Numerical
/// Recipes*, 3rd ed., section 9.4, `rtsafe`). Returns a and dG/da at a.
pub fn steady_alpha_abs(t: f64, cd0: f64, cd1: f64, a_total: f64) -> (f64, f64) {
    let g_and_d = |a: f64| {
        let (s, c) = (t + a).sin_cos();
        let drag = cd0 + cd1 * a * a;
        let g = drag * c - a_total * a * s;
        let d = 2.0 * cd1 * a * c - drag * s - a_total * s - a_total * a * c;
        (g, d)
    };
    let (mut lo, mut hi) = (0.0_f64, FRAC_PI_2 - t);
    // A small-angle first guess: C_d0 = A a (t + a) for a << 1 (steep pitch).
    let mut a = {
        let guess = if t > 0.0 { cd0 / (a_total * t) } else { hi * 0.5 };
        if guess > 0.0 && guess < hi { guess } else { 0.5 * hi }
    };
    let (mut g, mut d) = g_and_d(a);
    for _ in 0..200 {
        if g > 0.0 {
            lo = a;
        } else {
            hi = a;
        }
        let newton = a - g / d;
        let next = if d != 0.0 && newton > lo && newton < hi { newton } else { 0.5 * (lo + hi) };
        let step = (next - a).abs();
        a = next;
        (g, d) = g_and_d(a);
        if g == 0.0 || step <= ALPHA_TOL * (1.0 + a) || hi - lo <= ALPHA_TOL {
            break;
        }
    }
    (a, d)
}

/// Net vertical force F_B - F_g = g (rho (V_g (1 - eps p) + dV) - m_g) (N).
pub fn net_buoyancy(p: &FlightParams, x: &FlightInput) -> f64 {
    G * (x.rho * (p.vg * (1.0 - p.epsilon * x.pressure_pa) + x.dv_m3) - p.mg)
}

/// The steady flight of one sample.
pub fn steady_flight(p: &FlightParams, x: &FlightInput) -> SteadyFlight {
    flight_with_gradient(p, x, &[]).0
}

/// The steady flight and the gradients of w and U with respect to the parameters `wrt`
/// (from the implicit-function theorem on the alpha equation, exact to rounding).
pub fn flight_with_gradient(
    p: &FlightParams,
    x: &FlightInput,
    wrt: &[FlightParam],
) -> (SteadyFlight, Vec<f64>, Vec<f64>) {
    flight_with_gradient_ext(p, x, wrt, false)
}

/// As [`flight_with_gradient`]; with `continuation`, where U^2 < 0 the speed continues as
/// U = -sqrt(-U^2) (the glider "flies backwards") instead of stopping, so that the residuals of
/// stalled samples keep a gradient that points back to the right buoyancy. The calibration
/// uses it only to approach the optimum; it always finishes on the physical model.
pub(crate) fn flight_with_gradient_ext(
    p: &FlightParams,
    x: &FlightInput,
    wrt: &[FlightParam],
    continuation: bool,
) -> (SteadyFlight, Vec<f64>, Vec<f64>) {
    let (cd1, a_total) = (p.cd1_value(), p.ah + p.a_w());
    let t = x.pitch.abs();
    let sign = if x.pitch < 0.0 { -1.0 } else { 1.0 };
    let (a, dg_da) = steady_alpha_abs(t, p.cd0, cd1, a_total);
    let (sin_g, cos_g) = (t + a).sin_cos();
    let drag = p.cd0 + cd1 * a * a;
    let b = net_buoyancy(p, x);
    let u2 = 2.0 * sign * b * sin_g / (x.rho * p.s * drag);
    let mut dw = vec![0.0; wrt.len()];
    let mut du = vec![0.0; wrt.len()];
    let flies = u2 >= 0.0;
    let continued = continuation && u2 < 0.0;
    if !(u2 > 0.0 || continued) {
        return (SteadyFlight { alpha: sign * a, speed: 0.0, w: 0.0, flies }, dw, du);
    }
    let speed = if u2 > 0.0 { u2.sqrt() } else { -(-u2).sqrt() };
    let w = speed * sign * sin_g;
    let cot = cos_g / sin_g;
    for (k, &q) in wrt.iter().enumerate() {
        // dG/dq at fixed a, then da/dq = -(dG/dq)/(dG/da); dC = dC_d0 + a^2 dC_d1 + 2 C_d1 a da.
        let (dg_dq, dc_dq_direct, db_dq) = match q {
            FlightParam::Cd0 => (cos_g, 1.0, 0.0),
            FlightParam::Cd1 => (a * a * cos_g, a * a, 0.0),
            FlightParam::Ah => (-a * sin_g, 0.0, 0.0),
            FlightParam::Mg => (0.0, 0.0, -G),
            FlightParam::Vg => (0.0, 0.0, G * x.rho * (1.0 - p.epsilon * x.pressure_pa)),
            FlightParam::Epsilon => (0.0, 0.0, -G * x.rho * p.vg * x.pressure_pa),
            FlightParam::S | FlightParam::Ar | FlightParam::Sweep => {
                unreachable!("{q} is not fittable")
            }
        };
        let da = -dg_dq / dg_da;
        let dc = dc_dq_direct + 2.0 * cd1 * a * da;
        let common = 0.5 * db_dq / b - 0.5 * dc / drag;
        dw[k] = w * (1.5 * cot * da + common);
        du[k] = speed * (0.5 * cot * da + common);
    }
    (SteadyFlight { alpha: sign * a, speed, w, flies }, dw, du)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The sample `x` with its net buoyancy reversed (through the excess volume).
    fn buoyancy_reversed(p: &FlightParams, x: &FlightInput) -> FlightInput {
        let dv_m3 = -x.dv_m3 + 2.0 * (p.mg / x.rho - p.vg * (1.0 - p.epsilon * x.pressure_pa));
        FlightInput { dv_m3, ..*x }
    }

    fn comet_like() -> (FlightParams, FlightInput) {
        let p = FlightParams { cd1: Some(10.5), ..FlightParams::default() };
        let x = FlightInput { pitch: -0.45, rho: 1006.0, pressure_pa: 2.5e5, dv_m3: -231e-6 };
        (p, x)
    }

    /// Each parameter's range is checked at its limit: zero refused where it must be positive
    /// and accepted where it may be zero, the sweep in [0, 90) deg, non-finite values refused;
    /// an accepted value is stored (C_d1 then fixed).
    #[test]
    fn each_range_is_checked_at_its_limit() {
        use FlightParam::*;
        for (param, zero_ok) in [
            (Cd0, false),
            (Cd1, true),
            (Ah, true),
            (Epsilon, true),
            (Mg, false),
            (Vg, false),
            (S, false),
            (Ar, false),
            (Sweep, true),
        ] {
            let mut p = FlightParams::default();
            assert_eq!(p.set(param, 0.0).is_ok(), zero_ok, "{param} = 0");
            for bad in [-1e-9, f64::NAN, f64::INFINITY] {
                match p.set(param, bad) {
                    Err(FlightError::InvalidValue { name, .. }) => assert_eq!(name, param.name()),
                    other => panic!("{param} = {bad}: {other:?}"),
                }
            }
            p.set(param, 0.5).unwrap();
            assert_eq!(p.get(param), 0.5, "{param}");
        }
        let mut p = FlightParams::default();
        assert!(p.set(Sweep, 90.0).is_err() && p.set(Sweep, 89.9).is_ok());
        p.set(Cd1, 12.0).unwrap();
        assert_eq!((p.cd1, p.cd1_value()), (Some(12.0), 12.0));
    }

    #[test]
    fn wing_parameterisation_matches_gliderflight() {
        // gliderflight 1.2.1 prints aw = 3.7342698372847303 for AR = 7, Omega = 43 deg.
        let p = FlightParams::default();
        assert!((p.a_w() - 3.7342698372847303).abs() < 1e-13);
        let expected = 3.7342698372847303_f64.powi(2) / (PI * 0.8 * 7.0) + 9.7;
        assert!((p.cd1_value() - expected).abs() < 1e-12);
    }

    #[test]
    fn angle_of_attack_solves_the_steady_equation_for_all_pitches() {
        let (p, _) = comet_like();
        let (cd1, at) = (p.cd1_value(), p.ah + p.a_w());
        for k in 0..=400 {
            let t = k as f64 / 400.0 * 1.5;
            let (a, _) = steady_alpha_abs(t, p.cd0, cd1, at);
            assert!(a > 0.0 && a < FRAC_PI_2 - t, "t {t} a {a}");
            let resid = (p.cd0 + cd1 * a * a) * (t + a).cos() - at * a * (t + a).sin();
            assert!(resid.abs() < 1e-13, "t {t} residual {resid:e}");
        }
    }

    /// The safeguarded Newton iteration finds the bracketed root for coefficients far from
    /// comet's too (drag 1e-3 to 1, induced drag 0 to 100, lift slope 0.05 to 50, pitch 0 to
    /// 89.9 deg), where plain Newton steps from the first guess leave the bracket: the root
    /// lies inside `(0, pi/2 - t)`, within 10 tolerances of the stop (`|G / G'|`), and the
    /// returned `dG/da` is the central difference of G.
    #[test]
    fn the_root_is_found_for_extreme_coefficients() {
        let mut worst = 0.0f64;
        for cd0 in [1e-3, 0.03, 0.15, 1.0] {
            for cd1 in [0.0, 1.0, 10.5, 100.0] {
                for a_total in [0.05, 0.5, 5.0, 50.0] {
                    for k in 0..=60 {
                        let t = k as f64 / 60.0 * 1.569;
                        let (a, d) = steady_alpha_abs(t, cd0, cd1, a_total);
                        assert!(a > 0.0 && a < FRAC_PI_2 - t, "t {t} cd0 {cd0} cd1 {cd1} A {a_total}: a {a}");
                        let gd = |a: f64| (cd0 + cd1 * a * a) * (t + a).cos() - a_total * a * (t + a).sin();
                        let h = 1e-7 * a;
                        let fd = (gd(a + h) - gd(a - h)) / (2.0 * h);
                        // The distance to the root, G / G', within 10 tolerances of the stop.
                        let off = (gd(a) / fd).abs() / (1.0 + a);
                        worst = worst.max(off);
                        assert!(
                            off <= 10.0 * ALPHA_TOL,
                            "t {t} cd0 {cd0} cd1 {cd1} A {a_total}: {off:e} from the root"
                        );
                        assert!((d - fd).abs() <= 1e-5 * fd.abs().max(1e-3), "dG/da {d} vs {fd}");
                    }
                }
            }
        }
        assert!(worst <= 10.0 * ALPHA_TOL, "{worst:e}");
    }

    #[test]
    fn dives_and_climbs_are_mirror_images() {
        let (p, mut x) = comet_like();
        let dive = steady_flight(&p, &x);
        assert!(dive.flies && dive.w < 0.0 && dive.alpha < 0.0);
        x = buoyancy_reversed(&p, &FlightInput { pitch: -x.pitch, ..x });
        let climb = steady_flight(&p, &x);
        assert!((climb.w + dive.w).abs() < 1e-12 && (climb.alpha + dive.alpha).abs() < 1e-15);
        // Wrong-signed buoyancy for the pitch: no steady flight, U = w = 0 (gliderflight).
        x.pitch = -x.pitch;
        let stalled = steady_flight(&p, &x);
        assert!(!stalled.flies && stalled.speed == 0.0 && stalled.w == 0.0);
        // Its angle of attack is still the steady one of its pitch (the dive's here).
        assert_eq!(stalled.alpha, dive.alpha);
    }

    /// The gradients of w and U of the model (with or without the continuation) agree with
    /// central differences of it.
    fn assert_gradient_matches_central_differences(p: &FlightParams, x: &FlightInput, continuation: bool) {
        let (_, dw, du) = flight_with_gradient_ext(p, x, &FlightParam::FITTABLE, continuation);
        for (k, &q) in FlightParam::FITTABLE.iter().enumerate() {
            let h = 1e-6 * p.get(q).abs().max(1e-12);
            let at = |v: f64| {
                let mut pp = *p;
                pp.set(q, v).unwrap();
                flight_with_gradient_ext(&pp, x, &[], continuation).0
            };
            let (fp, fm) = (at(p.get(q) + h), at(p.get(q) - h));
            let (fdw, fdu) = ((fp.w - fm.w) / (2.0 * h), (fp.speed - fm.speed) / (2.0 * h));
            // Central differences are O(h^2) accurate: 1e-6 relative is ample.
            assert!((fdw - dw[k]).abs() <= 1e-6 * dw[k].abs().max(1e-9), "{q}: {fdw:e} vs {:e}", dw[k]);
            assert!((fdu - du[k]).abs() <= 1e-6 * du[k].abs().max(1e-9), "{q}: {fdu:e} vs {:e}", du[k]);
        }
    }

    #[test]
    fn analytic_gradient_matches_central_differences() {
        let (p, x) = comet_like();
        assert_gradient_matches_central_differences(&p, &x, false);
    }

    /// With the continuation, a sample whose buoyancy has the wrong sign for its pitch flies
    /// backwards: its U and w are those of the same pitch with the buoyancy reversed, negated
    /// (U = -sqrt(-U^2), the squared speed being odd in the buoyancy), and their gradients are
    /// the continued model's central differences; without it the sample stalls. Exactly
    /// neutral buoyancy (U^2 = 0) is at rest, with zero (never NaN) gradients, either way.
    #[test]
    fn the_continuation_flies_stalled_samples_backwards() {
        let (p, x0) = comet_like();
        let dive = steady_flight(&p, &x0);
        assert!(dive.flies && dive.speed > 0.0);
        let x = buoyancy_reversed(&p, &x0);
        assert!((net_buoyancy(&p, &x) + net_buoyancy(&p, &x0)).abs() < 1e-12);
        let (stalled, ..) = flight_with_gradient_ext(&p, &x, &[], false);
        assert!(!stalled.flies && stalled.speed == 0.0 && stalled.w == 0.0);
        let (backwards, ..) = flight_with_gradient_ext(&p, &x, &[], true);
        assert!(!backwards.flies && backwards.alpha == dive.alpha);
        assert!((backwards.speed + dive.speed).abs() < 1e-12 * dive.speed, "{backwards:?} vs {dive:?}");
        assert!((backwards.w + dive.w).abs() < 1e-12 * dive.w.abs(), "{backwards:?} vs {dive:?}");
        assert_gradient_matches_central_differences(&p, &x, true);
        // Neutral buoyancy: no excess volume, at the surface, the mass of the displaced water.
        let (mut p, mut x) = comet_like();
        (x.dv_m3, x.pressure_pa) = (0.0, 0.0);
        p.set(FlightParam::Mg, x.rho * p.vg).unwrap();
        assert_eq!(net_buoyancy(&p, &x), 0.0);
        for continuation in [false, true] {
            let (f, dw, du) = flight_with_gradient_ext(&p, &x, &FlightParam::FITTABLE, continuation);
            assert!(f.speed == 0.0 && f.w == 0.0, "{f:?}");
            assert!(dw.iter().chain(&du).all(|d| *d == 0.0), "continuation {continuation}: {dw:?} {du:?}");
        }
    }
}
