//! The power balance of the 6-DOF twin-engine glider with its lateral hydrodynamics on: with
//! the fills held, the glider and its added fluid are a rigid body under gravity, buoyancy and
//! the viscous loads, so
//!
//! ```text
//! d/dt (T + U) = F_hydro . v + T_hydro . Omega = -D V + T_hydro . Omega
//! T = 1/2 v^T M v + 1/2 Omega^T J Omega + 1/2 mbar |v + Omega x r_P|^2
//! U = -g [ (m_h + m_b - m) z + mbar (z + (R r_P)_3) ]        (z down)
//! ```
//!
//! (lift and side force are perpendicular to the velocity and do no work). Everything on the
//! right and in `T + U` is written here from these definitions, with the loads in the current
//! frame built geometrically from the velocity (`c1 = v / V`, `c3 = c1 x e2 / |c1 x e2|`,
//! `c2 = c3 x c1`), not from the model's `R_BC`; `d/dt (T + U)` is exact, a dual number along
//! the model's right-hand side. A wrong sign or axis in the transformation of the side force
//! or of the lateral moments, a damping on the wrong rate or a missing inertial term breaks the
//! balance by an amount of the order of the loads.
use ballast_actuator::TwinEngines;
use glider_model::six_dof::{Attitude, EulerZyx, QuadraticHydro3d, SixDofSection, TwinGlider3d};
use glider_model::{Scalar, VehicleFile};
use nalgebra::SVector;
use num_dual::Dual64;
use proptest::prelude::*;

type V3<T> = [T; 3];

fn cross<T: Scalar>(a: &V3<T>, b: &V3<T>) -> V3<T> {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

fn dot(a: &V3<f64>, b: &V3<f64>) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// `T + U` at the Euler-angle state `y = [x, y, z, phi, theta, psi, Omega, v]` with the
/// movable mass at `rp` and ballast `mb`.
fn energy<T: Scalar>(g: &TwinGlider3d<f64, QuadraticHydro3d>, y: &[T; 12], rp: &V3<f64>, mb: f64) -> T {
    let p = &g.vehicle.planar;
    let ms = p.hull_mass + mb;
    let m = [ms + p.added_mass_axial, ms + g.vehicle.added_mass_lateral, ms + p.added_mass_normal];
    let j = [g.vehicle.roll_inertia, p.pitch_inertia, g.vehicle.yaw_inertia];
    let (om, v) = ([y[6], y[7], y[8]], [y[9], y[10], y[11]]);
    let rp_t = rp.map(T::from);
    let w = cross(&om, &rp_t);
    let half = T::from(0.5);
    let mut kinetic = T::from(0.0);
    for i in 0..3 {
        let vp = v[i] + w[i];
        kinetic +=
            half * (T::from(m[i]) * v[i] * v[i] + T::from(j[i]) * om[i] * om[i] + T::from(p.movable_mass) * vp * vp);
    }
    let r = EulerZyx { phi: y[3], theta: y[4], psi: y[5] }.rotation();
    let z_mass = y[2] + r[2][0] * rp_t[0] + r[2][1] * rp_t[1] + r[2][2] * rp_t[2];
    let potential = -T::from(p.gravity) * (T::from(ms - p.displaced_mass) * y[2] + T::from(p.movable_mass) * z_mass);
    kinetic + potential
}

/// `-D V + T_hydro . Omega` from the definitions of the quadratic 3D model.
fn hydro_power(h: &QuadraticHydro3d, om: &V3<f64>, v: &V3<f64>) -> f64 {
    let speed = dot(v, v).sqrt();
    let (alpha, beta) = (v[2].atan2(v[0]), (v[1] / speed).asin());
    let q = speed * speed;
    let k = &h.planar;
    let drag = (k.k_d0 + k.k_d * alpha * alpha) * q;
    let c1 = v.map(|x| x / speed);
    let n = cross(&c1, &[0.0, 1.0, 0.0]);
    let c3 = n.map(|x| x / dot(&n, &n).sqrt());
    let c2 = cross(&c3, &c1);
    let t = [h.k_mr * beta * q, (k.k_m0 + k.k_m * alpha) * q, h.k_my * beta * q];
    let body: V3<f64> =
        std::array::from_fn(|i| t[0] * c1[i] + t[1] * c2[i] + t[2] * c3[i] + [h.k_p, k.k_omega2, h.k_r][i] * om[i]);
    -drag * speed + dot(&body, om)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// At random states (roll and pitch to +-57 deg, sideslip and attack to +-17 deg, turning
    /// rates to 0.3 rad/s, any fills and roll offset) and lateral coefficients scaled by 0.5 to
    /// 2 from the defaults, `d/dt (T + U)` equals the hydrodynamic power to 1e-10 of the largest
    /// power term (drag, moment, gravity: a dual-number derivative and a sum of a few terms
    /// agree to rounding, observed ~1e-15).
    #[test]
    fn power_of_the_hydrodynamic_loads_is_the_rate_of_energy(
        att in prop::array::uniform3(-1.0f64..1.0),
        om in prop::array::uniform3(-0.3f64..0.3),
        speed in 0.2f64..0.6,
        alpha in -0.3f64..0.3,
        beta in -0.3f64..0.3,
        fills in (0.1f64..0.9, 0.1f64..0.9),
        rp2 in -0.05f64..0.05,
        lateral in prop::array::uniform5(0.5f64..2.0),
        k_omega2 in -50.0f64..0.0,
    ) {
        let file = VehicleFile::report();
        let (vehicle, mut hydro) = SixDofSection::resolve(&file);
        hydro.k_beta *= lateral[0];
        hydro.k_mr *= lateral[1];
        hydro.k_my *= lateral[2];
        hydro.k_p *= lateral[3];
        hydro.k_r *= lateral[4];
        hydro.planar.k_omega2 = k_omega2;
        let engines = TwinEngines::new(0.5, -0.5, 1.0).unwrap();
        let g = TwinGlider3d { vehicle, engines, hydro, rp2 };
        let (rp, mb) = g.mass_position(fills);
        let v = [speed * alpha.cos() * beta.cos(), speed * beta.sin(), speed * alpha.sin() * beta.cos()];
        let y: [f64; 12] = [0.0, 0.0, 50.0, att[0], att[1], att[2], om[0], om[1], om[2], v[0], v[1], v[2]];
        let yd = g.rhs::<EulerZyx<f64>, 12>(&SVector::from(y), fills);
        let dual: [Dual64; 12] = std::array::from_fn(|i| Dual64::new(y[i], yd[i]));
        let rate = energy(&g, &dual, &rp, mb).eps;
        let power = hydro_power(&hydro, &om, &v);
        let p = &vehicle.planar;
        let down = EulerZyx { phi: att[0], theta: att[1], psi: att[2] }.down_in_body();
        let scale = [
            (hydro.planar.k_d0 + hydro.planar.k_d * alpha * alpha) * speed.powi(3),
            power.abs(),
            p.gravity * (p.hull_mass + mb + p.movable_mass - p.displaced_mass).abs() * dot(&down, &v).abs(),
            p.gravity * p.movable_mass * dot(&cross(&rp, &down), &om).abs(),
        ]
        .into_iter()
        .fold(0.0, f64::max);
        prop_assert!((rate - power).abs() <= 1e-10 * scale,
            "d(T + U)/dt = {rate:e}, hydrodynamic power {power:e} (scale {scale:e})");
    }
}

/// In a steady spiral the kinetic energy is constant and the movable mass turns about the
/// vertical through the centre of buoyancy (`Omega x r_P` is horizontal for `Omega = omega
/// R^T e3`), so the hydrodynamic power balances the net weight's descent alone:
/// `-D V + T_hydro . Omega = -g (m_h + m_b + mbar - m) z'`. The spirals of the report's glider
/// (the steady glide at -30 deg, 0.4 m/s) with roll offsets up to 2 cm, with the loads and the
/// net weight written here, agree to 1e-9 of the drag power (the Newton residual is 1e-13 m/s^2).
#[test]
fn steady_spirals_dissipate_the_net_weights_work() {
    use glider_model::GlideSpec;
    use glider_model::six_dof::steady_spiral;
    use glider_model::steady::{steady_glide, twin_fills};
    let file = VehicleFile::report();
    let (v3, h3) = SixDofSection::resolve(&file);
    let engines = file.require_engines().unwrap();
    let s = steady_glide(&file.vehicle, &file.hydrodynamics, (-30f64).to_radians(), GlideSpec::Speed(0.4)).unwrap();
    let fills = twin_fills(&file.vehicle, &engines, &s).unwrap();
    let p = &v3.planar;
    for rp2 in [0.005, 0.01, 0.02, -0.015] {
        let g = TwinGlider3d { vehicle: v3, engines, hydro: h3, rp2 };
        let sp = steady_spiral(&g, fills, &s).unwrap();
        assert!(sp.turn_rate.abs() > 5e-4 && sp.beta.abs() > 1e-3, "a real turn: {sp:?}");
        let power = hydro_power(&h3, &sp.omega, &sp.v);
        let (_, mb) = g.mass_position(fills);
        let weight_power = -p.gravity * (p.hull_mass + mb + p.movable_mass - p.displaced_mass) * sp.descent_rate;
        let drag = (h3.planar.k_d0 + h3.planar.k_d * sp.alpha * sp.alpha) * sp.speed.powi(3);
        assert!(
            (power - weight_power).abs() <= 1e-9 * drag,
            "rP2 = {rp2}: hydrodynamic power {power:e}, net weight {weight_power:e}, drag power {drag:e}"
        );
    }
}
