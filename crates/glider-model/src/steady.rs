//! Steady wings-level glides (Leonard & Graver 2001, eqs. 39-46; docs/model.md, "Steady glides").
//!
//! For a glide-path angle `xi` the angle of attack is the small root of
//! `K_D alpha^2 + K_L tan(xi) alpha + K_D0 + K_L0 tan(xi) = 0`; then the excess mass
//! `m0 = [-sin(xi) (K_D0 + K_D alpha^2) + cos(xi) (K_L0 + K_L alpha)] V^2 / g` and the
//! movable-mass position that trims the moment follow.
use crate::{ModelError, QuadraticHydro, Vehicle};
use ballast_actuator::TwinEngines;

/// How the steady glide is specified besides its angle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum GlideSpec {
    /// Speed V [m/s].
    Speed(f64),
    /// Excess mass m0 (kg) (positive: heavy, descends).
    ExcessMass(f64),
}

/// A steady glide and the internal-mass configuration that holds it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteadyGlide {
    /// Glide-path angle xi (rad) (negative: descending).
    pub xi: f64,
    /// Angle of attack alpha (rad).
    pub alpha: f64,
    /// Pitch theta = xi + alpha (rad).
    pub theta: f64,
    /// Speed V [m/s].
    pub speed: f64,
    /// Body velocity v1 = V cos(alpha) [m/s].
    pub v1: f64,
    /// Body velocity v3 = V sin(alpha) [m/s].
    pub v3: f64,
    /// Excess mass m0 (kg).
    pub excess_mass: f64,
    /// Variable ballast m_b = (m - m_h - mbar) + m0 (kg).
    pub ballast_mass: f64,
    /// Movable-mass position rP1 (m) (rP3 is the vehicle's).
    pub rp1: f64,
    /// Movable-mass momentum PP1 = mbar v1 [kg m/s].
    pub pp1: f64,
    /// Movable-mass momentum PP3 = mbar v3 [kg m/s].
    pub pp3: f64,
    /// How the glide was specified besides its angle.
    pub spec: GlideSpec,
}

/// The shallowest feasible glide angle (rad) in the direction of `sign` (-1 descending,
/// +1 ascending), where the discriminant of the angle-of-attack quadratic vanishes:
/// `K_L^2 t^2 - 4 K_L0 K_D t - 4 K_D0 K_D = 0` for `t = tan(xi)`.
pub fn min_glide_angle(h: &QuadraticHydro, sign: f64) -> f64 {
    let (a, b, c) = (h.k_l * h.k_l, -4.0 * h.k_l0 * h.k_d, -4.0 * h.k_d0 * h.k_d);
    let disc = (b * b - 4.0 * a * c).max(0.0).sqrt();
    let t = if sign < 0.0 { (-b - disc) / (2.0 * a) } else { (-b + disc) / (2.0 * a) };
    if t.is_nan() {
        // K_L^2 underflows (a lift slope like 1e-300): without lift no glide is shallower
        // than vertical.
        return sign.signum() * std::f64::consts::FRAC_PI_2;
    }
    t.atan()
}

/// The angle of attack (rad) of a steady glide at `xi` (rad), or the reason there is none.
pub fn angle_of_attack(h: &QuadraticHydro, xi: f64) -> Result<f64, ModelError> {
    if !(xi.is_finite() && xi.abs() < std::f64::consts::FRAC_PI_2 && xi != 0.0) {
        return Err(ModelError::Infeasible {
            field: "glide_angle_deg",
            value: xi.to_degrees(),
            reason: "a steady glide needs 0 < |xi| < 90 deg (a glider cannot glide level or vertically)".into(),
        });
    }
    let t = xi.tan();
    let direction = if xi < 0.0 { "descending" } else { "ascending" };
    let too_shallow = || ModelError::GlideTooShallow {
        xi_deg: xi.to_degrees(),
        min_deg: min_glide_angle(h, xi.signum()).to_degrees().abs(),
        direction,
    };
    if h.k_d == 0.0 {
        // Linear equation K_L t alpha + K_D0 + K_L0 t = 0.
        let alpha = -(h.k_d0 + h.k_l0 * t) / (h.k_l * t);
        return if alpha.is_finite() { Ok(alpha) } else { Err(too_shallow()) };
    }
    let p = h.k_l / h.k_d * t;
    let q = (h.k_d0 + h.k_l0 * t) / h.k_d;
    let disc = p * p - 4.0 * q;
    if disc < 0.0 {
        return Err(too_shallow());
    }
    // Small root of alpha^2 + p alpha + q = 0 in the cancellation-free form 2q / (-p -+ sqrt).
    let big = -p - p.signum() * disc.sqrt();
    let alpha = if big != 0.0 { 2.0 * q / big } else { -0.5 * p };
    Ok(alpha)
}

/// The steady glide at `xi` (rad) for the movable-mass glider (no engines).
pub fn steady_glide(v: &Vehicle, h: &QuadraticHydro, xi: f64, spec: GlideSpec) -> Result<SteadyGlide, ModelError> {
    let alpha = angle_of_attack(h, xi)?;
    let (sx, cx) = xi.sin_cos();
    // m0 g = kappa V^2.
    let kappa = -sx * (h.k_d0 + h.k_d * alpha * alpha) + cx * (h.k_l0 + h.k_l * alpha);
    let g = v.gravity;
    let (speed, m0) = match spec {
        GlideSpec::Speed(speed) => {
            if !(speed.is_finite() && speed > 0.0) {
                return Err(ModelError::Infeasible { field: "speed", value: speed, reason: "must be positive".into() });
            }
            (speed, kappa * speed * speed / g)
        }
        GlideSpec::ExcessMass(m0) => {
            let v_sq = m0 * g / kappa;
            if !(m0.is_finite() && m0 != 0.0 && v_sq > 0.0 && v_sq.is_finite()) {
                let need = if kappa > 0.0 { "positive (heavy)" } else { "negative (light)" };
                return Err(ModelError::Infeasible {
                    field: "excess_mass",
                    value: m0,
                    reason: format!("a glide at xi = {:.4} deg needs a {need} excess mass", xi.to_degrees()),
                });
            }
            (v_sq.sqrt(), m0)
        }
    };
    let theta = xi + alpha;
    let (v1, v3) = (speed * alpha.cos(), speed * alpha.sin());
    let mbar = v.movable_mass;
    let rp1 = -v.movable_mass_z * theta.tan()
        + ((v.added_mass_normal - v.added_mass_axial) * v1 * v3 + (h.k_m0 + h.k_m * alpha) * speed * speed)
            / (mbar * g * theta.cos());
    Ok(SteadyGlide {
        xi,
        alpha,
        theta,
        speed,
        v1,
        v3,
        excess_mass: m0,
        ballast_mass: v.neutral_ballast() + m0,
        rp1,
        pp1: mbar * v1,
        pp3: mbar * v3,
        spec,
    })
}

/// The engine fills `(m_bf, m_ba)` that hold a steady glide, or an error naming the engine
/// whose fill would leave `0..=capacity`.
pub fn twin_fills(v: &Vehicle, engines: &TwinEngines, glide: &SteadyGlide) -> Result<(f64, f64), ModelError> {
    let (fore, aft) = engines.fills_for(glide.ballast_mass, glide.rp1, v.movable_mass);
    for (engine, fill) in [("fore", fore), ("aft", aft)] {
        if !(-1e-12..=engines.capacity + 1e-12).contains(&fill) {
            return Err(ModelError::FillOutOfRange {
                engine,
                fill,
                capacity: engines.capacity,
                ballast: glide.ballast_mass,
                rp1: glide.rp1,
                spec: match glide.spec {
                    GlideSpec::Speed(_) => "speed",
                    GlideSpec::ExcessMass(_) => "excess mass",
                },
            });
        }
    }
    Ok((fore.clamp(0.0, engines.capacity), aft.clamp(0.0, engines.capacity)))
}

impl SteadyGlide {
    /// The state `x, z, theta, Omega2, v1, v3` of the twin-engine model (at the origin).
    pub fn twin_state(&self) -> nalgebra::SVector<f64, 6> {
        nalgebra::SVector::<f64, 6>::from([0.0, 0.0, self.theta, 0.0, self.v1, self.v3])
    }

    /// The state of the general model (at the origin) for a vehicle with `rP3 = rp3`.
    pub fn general_state(&self, rp3: f64) -> nalgebra::SVector<f64, 11> {
        nalgebra::SVector::<f64, 11>::from([
            0.0,
            0.0,
            self.theta,
            0.0,
            self.v1,
            self.v3,
            self.rp1,
            rp3,
            self.pp1,
            self.pp3,
            self.ballast_mass,
        ])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::TwinEngineGlider;
    use std::f64::consts::FRAC_PI_2;

    /// Coefficients with every term present (the report's K_L0 and K_M0 are zero).
    fn full() -> QuadraticHydro {
        QuadraticHydro { k_l0: 0.4, k_l: 132.5, k_d0: 2.15, k_d: 25.0, k_m0: 0.3, k_m: -100.0, k_omega2: -50.0 }
    }

    /// Without K_L0 the shallowest glide is the classic `tan(xi) = 2 sqrt(K_D0 K_D) / K_L`
    /// (Leonard & Graver 2001), the same both ways; with K_L0 the angle-of-attack quadratic's
    /// discriminant `(K_L t)^2 - 4 K_D (K_D0 + K_L0 t)` vanishes there, glides 1e-6 rad steeper
    /// exist and 1e-6 rad shallower do not (the error quoting that angle); a lift slope that
    /// underflows leaves only the vertical.
    #[test]
    fn the_shallowest_glide_is_where_the_angle_of_attack_ceases_to_exist() {
        let r = QuadraticHydro::report();
        let classic = (2.0 * (r.k_d0 * r.k_d).sqrt() / r.k_l).atan();
        assert!((min_glide_angle(&r, -1.0) + classic).abs() < 1e-15, "{}", min_glide_angle(&r, -1.0));
        assert!((min_glide_angle(&r, 1.0) - classic).abs() < 1e-15);
        let h = full();
        let (down, up) = (min_glide_angle(&h, -1.0), min_glide_angle(&h, 1.0));
        assert!(down < 0.0 && up > 0.0 && (down + up).abs() > 1e-3, "{down} {up}");
        for xi in [down, up] {
            let t = xi.tan();
            let disc = (h.k_l * t).powi(2) - 4.0 * h.k_d * (h.k_d0 + h.k_l0 * t);
            assert!(disc.abs() < 1e-12 * (h.k_l * t).powi(2), "{xi}: {disc}");
            assert!(angle_of_attack(&h, xi * (1.0 + 1e-6)).is_ok(), "{xi}");
            match angle_of_attack(&h, xi * (1.0 - 1e-6)) {
                Err(ModelError::GlideTooShallow { min_deg, direction, .. }) => {
                    assert!((min_deg - xi.to_degrees().abs()).abs() < 1e-12, "{min_deg}");
                    assert_eq!(direction, if xi < 0.0 { "descending" } else { "ascending" });
                }
                other => panic!("{xi}: {other:?}"),
            }
        }
        let no_lift = QuadraticHydro { k_l: 1e-300, ..r };
        assert_eq!((min_glide_angle(&no_lift, -1.0), min_glide_angle(&no_lift, 1.0)), (-FRAC_PI_2, FRAC_PI_2));
    }

    /// The angle of attack is the small root of its quadratic (residual at rounding, the other
    /// root larger), the root of the linear equation without induced drag, and an error for
    /// level, vertical and non-finite glide angles and for a glider without lift or drag slope.
    #[test]
    fn the_angle_of_attack_is_the_small_root() {
        let h = full();
        for xi_deg in [-80.0, -45.0, -25.0, -15.0, 15.0, 25.0, 45.0, 80.0] {
            let xi = f64::to_radians(xi_deg);
            let t = xi.tan();
            let a = angle_of_attack(&h, xi).unwrap();
            let (qa, qb, qc) = (h.k_d, h.k_l * t, h.k_d0 + h.k_l0 * t);
            let scale = qb.abs() * a.abs() + qc.abs();
            assert!((qa * a * a + qb * a + qc).abs() < 1e-13 * scale, "{xi_deg}: alpha {a}");
            let other = -qb / qa - a;
            assert!(a.abs() < other.abs(), "{xi_deg}: {a} vs {other}");
            // Without K_L0 the lift that holds a descent needs alpha > 0, a climb alpha < 0.
            let a0 = angle_of_attack(&QuadraticHydro::report(), xi).unwrap();
            assert_eq!(a0 > 0.0, xi < 0.0, "{xi_deg}: {a0}");
        }
        let linear = QuadraticHydro { k_d: 0.0, ..h };
        for xi_deg in [-30.0, 30.0] {
            let xi = f64::to_radians(xi_deg);
            let t = xi.tan();
            let a = angle_of_attack(&linear, xi).unwrap();
            assert!((h.k_l * t * a + h.k_d0 + h.k_l0 * t).abs() < 1e-13, "{xi_deg}: {a}");
        }
        // No lift slope and no lift or drag at zero angle: the double root alpha = 0.
        let double = QuadraticHydro { k_l0: 0.0, k_l: 0.0, k_d0: 0.0, ..h };
        assert_eq!(angle_of_attack(&double, -0.5).unwrap(), 0.0);
        let flat = QuadraticHydro { k_l: 0.0, k_d: 0.0, ..h };
        assert!(matches!(angle_of_attack(&flat, -0.5), Err(ModelError::GlideTooShallow { .. })));
        for xi in [0.0, FRAC_PI_2, -FRAC_PI_2, f64::NAN, f64::INFINITY] {
            match angle_of_attack(&h, xi) {
                Err(ModelError::Infeasible { field: "glide_angle_deg", .. }) => {}
                other => panic!("{xi}: {other:?}"),
            }
        }
        assert!(angle_of_attack(&h, -(FRAC_PI_2 - 1e-9)).is_ok());
    }

    /// A steady glide is an equilibrium of the twin-engine dynamics (the right-hand side,
    /// written separately): with every coefficient present, descending and ascending, given by
    /// speed or by excess mass, the rates of theta, Omega2, v1 and v3 vanish at its state and
    /// fills, and the vehicle moves along xi at V.
    #[test]
    fn steady_glides_are_equilibria_of_the_dynamics() {
        let g = TwinEngineGlider {
            vehicle: Vehicle::report(),
            engines: TwinEngines::new(0.5, -0.5, 1.0).unwrap(),
            hydro: full(),
        };
        let (v, h) = (&g.vehicle, &g.hydro);
        for (xi_deg, speed) in [(-30.0, 0.4), (-45.0, 0.3), (-20.0, 0.35), (30.0, 0.4), (45.0, 0.3), (20.0, 0.35)] {
            let xi = f64::to_radians(xi_deg);
            let by_speed = steady_glide(v, h, xi, GlideSpec::Speed(speed)).unwrap();
            let by_mass = steady_glide(v, h, xi, GlideSpec::ExcessMass(by_speed.excess_mass)).unwrap();
            assert!((by_mass.speed - speed).abs() < 1e-14, "{xi_deg}: {}", by_mass.speed);
            assert_eq!(by_speed.excess_mass > 0.0, xi < 0.0, "{xi_deg}: heavy descends");
            for glide in [by_speed, by_mass] {
                assert!((glide.ballast_mass - v.neutral_ballast() - glide.excess_mass).abs() < 1e-15);
                assert!((glide.pp1 - v.movable_mass * glide.v1).abs() < 1e-15);
                assert!((glide.pp3 - v.movable_mass * glide.v3).abs() < 1e-15);
                let fills = twin_fills(v, &g.engines, &glide).unwrap();
                let rate = g.rhs(&glide.twin_state(), fills);
                for i in 2..crate::twin::NS {
                    assert!(rate[i].abs() < 1e-12, "{xi_deg}: rate {i} = {}", rate[i]);
                }
                assert!(
                    (rate[0] - speed * xi.cos()).abs() < 1e-14 && (rate[1] + speed * xi.sin()).abs() < 1e-14,
                    "{rate:?}"
                );
            }
        }
    }

    /// Fills within 1e-12 kg outside the engines (rounding) are accepted and clamped; 5e-11 kg
    /// outside is an error naming the engine.
    #[test]
    fn fills_within_rounding_of_the_limits_are_clamped() {
        let v = Vehicle::report();
        let engines = TwinEngines::new(0.5, -0.5, 1.0).unwrap();
        let base = steady_glide(&v, &QuadraticHydro::report(), (-30f64).to_radians(), GlideSpec::Speed(0.4)).unwrap();
        // The glide whose fills are (fore, aft): m_b = fore + aft, mbar rP1 = 0.5 fore - 0.5 aft.
        let holding = |fore: f64, aft: f64| SteadyGlide {
            ballast_mass: fore + aft,
            rp1: (0.5 * fore - 0.5 * aft) / v.movable_mass,
            ..base
        };
        assert_eq!(twin_fills(&v, &engines, &holding(1.0 + 5e-13, 0.5)).unwrap().0, 1.0);
        assert_eq!(twin_fills(&v, &engines, &holding(0.6, -5e-13)).unwrap().1, 0.0);
        for (fore, aft, engine) in [(1.0 + 5e-11, 0.5, "fore"), (0.6, -5e-11, "aft")] {
            match twin_fills(&v, &engines, &holding(fore, aft)) {
                Err(ModelError::FillOutOfRange { engine: e, .. }) => assert_eq!(e, engine),
                other => panic!("({fore}, {aft}): {other:?}"),
            }
        }
    }

    /// Speeds and excess masses that admit no glide are errors naming what was given.
    #[test]
    fn impossible_speeds_and_excess_masses_are_named() {
        let (v, h) = (Vehicle::report(), full());
        let xi = (-30f64).to_radians();
        for speed in [0.0, -0.4, f64::NAN, f64::INFINITY] {
            match steady_glide(&v, &h, xi, GlideSpec::Speed(speed)) {
                Err(ModelError::Infeasible { field: "speed", .. }) => {}
                other => panic!("{speed}: {other:?}"),
            }
        }
        for (xi_deg, m0, need) in
            [(-30.0, -0.1, "positive (heavy)"), (30.0, 0.1, "negative (light)"), (-30.0, 0.0, "positive (heavy)")]
        {
            match steady_glide(&v, &h, f64::to_radians(xi_deg), GlideSpec::ExcessMass(m0)) {
                Err(ModelError::Infeasible { field: "excess_mass", reason, .. }) => {
                    assert!(reason.contains(need), "{xi_deg} {m0}: {reason}")
                }
                other => panic!("{xi_deg} {m0}: {other:?}"),
            }
        }
        for m0 in [f64::NAN, f64::INFINITY] {
            assert!(matches!(steady_glide(&v, &h, xi, GlideSpec::ExcessMass(m0)), Err(ModelError::Infeasible { .. })));
        }
    }

    /// Fills outside the engines name the engine and advise changing what the glide was given
    /// by: its speed, or its excess mass.
    #[test]
    fn out_of_range_fills_advise_changing_what_the_glide_was_given_by() {
        let (v, h) = (Vehicle::report(), QuadraticHydro::report());
        let engines = TwinEngines::new(0.5, -0.5, 1.0).unwrap();
        let xi = (-30f64).to_radians();
        let fast = steady_glide(&v, &h, xi, GlideSpec::Speed(3.0)).unwrap();
        let e = twin_fills(&v, &engines, &fast).unwrap_err();
        assert!(matches!(e, ModelError::FillOutOfRange { spec: "speed", .. }), "{e:?}");
        let text = e.to_string();
        assert!(text.ends_with("choose another glide angle or speed"), "{text}");
        assert!(text.contains("needs the fore engine") || text.contains("needs the aft engine"), "{text}");
        let heavy = steady_glide(&v, &h, xi, GlideSpec::ExcessMass(1.5)).unwrap();
        let text = twin_fills(&v, &engines, &heavy).unwrap_err().to_string();
        assert!(text.ends_with("choose another glide angle or excess mass"), "{text}");
        assert!(!text.contains("speed"), "{text}");
        // A glide the engines can hold, given either way, has the same fills.
        let slow = steady_glide(&v, &h, xi, GlideSpec::Speed(0.4)).unwrap();
        let same = steady_glide(&v, &h, xi, GlideSpec::ExcessMass(slow.excess_mass)).unwrap();
        let (a, b) = (twin_fills(&v, &engines, &slow).unwrap(), twin_fills(&v, &engines, &same).unwrap());
        assert!((a.0 - b.0).abs() < 1e-12 && (a.1 - b.1).abs() < 1e-12, "{a:?} {b:?}");
    }
}
