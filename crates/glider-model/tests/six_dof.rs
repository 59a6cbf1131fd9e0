//! Invariants of the 6-DOF model: rotations, kinematics,
//! energy of the free 3D glider, exact reduction to the planar model, steady spirals.
use ballast_actuator::{FillTrajectory, TwinEngines};
use glider_model::integrate::{Dop853, Dopri5, Integrator};
use glider_model::six_dof::kinematics::QUATERNION_GAIN;
use glider_model::six_dof::{
    Attitude, EulerZyx, GeneralGlider3d, NS_EULER, NS_QUAT, QuadraticHydro3d, SixDofSection, TwinGlider3d,
    UnitQuaternion, Vehicle3d, from_planar, steady_spiral,
};
use glider_model::steady::{steady_glide, twin_fills};
use glider_model::{GlideSpec, QuadraticHydro, TwinEngineGlider, Vehicle, VehicleFile};
use nalgebra::SVector;
use num_dual::Dual64;
use proptest::prelude::*;

type M3 = [[f64; 3]; 3];

fn mat_mul_t(a: &M3, b: &M3) -> M3 {
    // a^T b
    std::array::from_fn(|i| std::array::from_fn(|j| (0..3).map(|k| a[k][i] * b[k][j]).sum()))
}

fn det(r: &M3) -> f64 {
    r[0][0] * (r[1][1] * r[2][2] - r[1][2] * r[2][1]) - r[0][1] * (r[1][0] * r[2][2] - r[1][2] * r[2][0])
        + r[0][2] * (r[1][0] * r[2][1] - r[1][1] * r[2][0])
}

fn report3d() -> (Vehicle3d, QuadraticHydro3d) {
    SixDofSection::resolve(&VehicleFile::report())
}

const ANGLE: std::ops::Range<f64> = -3.1..3.1;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// R_zyx and R(q) are orthonormal with determinant +1, so R^-1 = R^T; the two agree.
    /// Tolerance 1e-14: a handful of roundings of products of numbers <= 1.
    #[test]
    fn rotations_are_proper_orthonormal(phi in ANGLE, theta in -1.5f64..1.5, psi in ANGLE) {
        let e = EulerZyx { phi, theta, psi };
        let q = e.to_quaternion();
        for r in [e.rotation(), q.rotation()] {
            let rtr = mat_mul_t(&r, &r);
            for i in 0..3 {
                for j in 0..3 {
                    let id = if i == j { 1.0 } else { 0.0 };
                    prop_assert!((rtr[i][j] - id).abs() < 1e-14, "R^T R [{i}{j}] = {}", rtr[i][j]);
                }
            }
            prop_assert!((det(&r) - 1.0).abs() < 1e-14);
        }
        let (ra, rb) = (e.rotation(), q.rotation());
        for i in 0..3 {
            for j in 0..3 {
                prop_assert!((ra[i][j] - rb[i][j]).abs() < 1e-14);
            }
        }
    }

    /// Away from theta = +-90 deg, integrating the Euler-angle and the quaternion kinematics
    /// under the same time-varying body rate gives the same attitude (rotation matrices within
    /// 1e-8: both integrated at rtol 1e-11, over 20 s), and the quaternion keeps |q| = 1 to 1e-10.
    #[test]
    fn euler_and_quaternion_kinematics_agree(phi in -1.0f64..1.0, theta in -0.8f64..0.8, psi in ANGLE,
                                             w in prop::array::uniform3(-0.1f64..0.1)) {
        let rate = |t: f64| [w[0] * (0.3 * t).cos(), w[1] + 0.02 * (0.5 * t).sin(), w[2] * (0.2 * t).cos()];
        let e0 = EulerZyx { phi, theta, psi };
        let eu = |t: f64, y: &SVector<f64, 3>| {
            let mut d = [0.0; 3];
            EulerZyx::read(y.as_slice()).rates(&rate(t), &mut d);
            SVector::from(d)
        };
        let qu = |t: f64, y: &SVector<f64, 4>| {
            let mut d = [0.0; 4];
            UnitQuaternion::read(y.as_slice()).rates(&rate(t), &mut d);
            SVector::from(d)
        };
        let integ = Dopri5::new(1e-11, 1e-13).unwrap();
        let mut y0 = [0.0; 3];
        e0.write(&mut y0);
        let mut q0 = [0.0; 4];
        e0.to_quaternion().write(&mut q0);
        let (ye, _) = integ.integrate(&eu, 0.0, &SVector::from(y0), 20.0, &[], &[], |_, _, _| {}).unwrap();
        let (yq, _) = integ.integrate(&qu, 0.0, &SVector::from(q0), 20.0, &[], &[], |_, _, _| {}).unwrap();
        let (ra, rb) = (EulerZyx::read(ye.as_slice()).rotation(), UnitQuaternion::read(yq.as_slice()).rotation());
        for i in 0..3 {
            for j in 0..3 {
                prop_assert!((ra[i][j] - rb[i][j]).abs() < 1e-8, "R[{i}{j}]: {} vs {}", ra[i][j], rb[i][j]);
            }
        }
        prop_assert!((UnitQuaternion::read(yq.as_slice()).norm_sq() - 1.0).abs() < 1e-10);
    }

    /// The free general 3D glider (no hydrodynamics, g = 0, free internal mass u = P_P x Omega)
    /// conserves its kinetic energy: dT/dt, exact by a dual number, vanishes at random states
    /// (to 1e-12 of T), and T is constant to 1e-8 relative over a 60-s integration (rtol 1e-11).
    #[test]
    fn free_3d_glider_conserves_energy(
        att in prop::array::uniform3(-1.0f64..1.0),
        om in prop::array::uniform3(-0.5f64..0.5),
        v in prop::array::uniform3(-0.5f64..0.5),
        rp in prop::array::uniform3(-0.3f64..0.3),
        pp in prop::array::uniform3(-3.0f64..3.0),
        mb in 0.5f64..1.5,
    ) {
        const N: usize = 19;
        let (v3, _) = report3d();
        let zero_h = QuadraticHydro3d::planar_only(QuadraticHydro::from_six([0.0; 6]));
        let free = Vehicle3d { planar: Vehicle { gravity: 0.0, ..v3.planar }, ..v3 };
        let g = GeneralGlider3d { vehicle: free, hydro: zero_h };
        let mut y = SVector::<f64, N>::zeros();
        for i in 0..3 {
            y[3 + i] = att[i];
            y[6 + i] = om[i];
            y[9 + i] = v[i];
            y[12 + i] = rp[i];
            y[15 + i] = pp[i];
        }
        y[18] = mb;
        let u = |y: &SVector<f64, N>| -> [f64; 3] {
            let (p, o) = ([y[15], y[16], y[17]], [y[6], y[7], y[8]]);
            [p[1] * o[2] - p[2] * o[1], p[2] * o[0] - p[0] * o[2], p[0] * o[1] - p[1] * o[0]]
        };
        let f = g.rhs::<EulerZyx<f64>, N>(&y, u(&y), 0.0);
        let gd = GeneralGlider3d { vehicle: free.cast::<Dual64>(), hydro: zero_h.cast::<Dual64>() };
        let yd: SVector<Dual64, N> = SVector::from_fn(|i, _| Dual64::new(y[i], f[i]));
        let rate = gd.kinetic_energy::<EulerZyx<Dual64>, N>(&yd).eps;
        let e0 = g.kinetic_energy::<EulerZyx<f64>, N>(&y);
        prop_assert!(rate.abs() <= 1e-12 * e0.max(1.0), "dT/dt = {rate}");
        let sys = |_t: f64, y: &SVector<f64, N>| g.rhs::<EulerZyx<f64>, N>(y, u(y), 0.0);
        let (y1, _) = Dopri5::new(1e-11, 1e-13).unwrap().integrate(&sys, 0.0, &y, 60.0, &[], &[], |_, _, _| {}).unwrap();
        let e1 = g.kinetic_energy::<EulerZyx<f64>, N>(&y1);
        prop_assert!(((e1 - e0) / e0).abs() < 1e-8, "E0 = {e0}, E1 = {e1}");
    }

    /// The rigidly attached (twin-engine) 3D glider, free (no hydrodynamics, g = 0), conserves
    /// 1/2 v^T M v + 1/2 Omega^T J Omega + |P_P|^2 / (2 mbar) with P_P = mbar (v + Omega x r_P):
    /// dT/dt vanishes to 1e-12 of T.
    #[test]
    fn free_twin_3d_glider_energy_rate_vanishes(
        om in prop::array::uniform3(-0.5f64..0.5),
        v in prop::array::uniform3(-0.5f64..0.5),
        rp2 in -0.05f64..0.05,
        fills in (0.0f64..1.0, 0.0f64..1.0),
    ) {
        let (v3, _) = report3d();
        let zero_h = QuadraticHydro3d::planar_only(QuadraticHydro::from_six([0.0; 6]));
        let free = Vehicle3d { planar: Vehicle { gravity: 0.0, ..v3.planar }, ..v3 };
        let engines = TwinEngines::new(0.5, -0.5, 1.0).unwrap();
        let g = TwinGlider3d { vehicle: free, engines, hydro: zero_h, rp2 };
        let down = [0.0, 0.0, 1.0];
        let (a, b) = g.accelerations(&down, &om, &v, fills);
        let gd = TwinGlider3d { vehicle: free.cast::<Dual64>(), engines, hydro: zero_h.cast::<Dual64>(), rp2: Dual64::from(rp2) };
        let omd: [Dual64; 3] = std::array::from_fn(|i| Dual64::new(om[i], a[i]));
        let vd: [Dual64; 3] = std::array::from_fn(|i| Dual64::new(v[i], b[i]));
        let rate = gd.kinetic_energy(&omd, &vd, (fills.0.into(), fills.1.into())).eps;
        let e = g.kinetic_energy(&om, &v, fills);
        prop_assert!(rate.abs() <= 1e-12 * e.max(1.0), "dT/dt = {rate}, T = {e}");
    }
}

/// The quaternion form integrates the full 6-DOF glider through a loop-free attitude near
/// theta = -90 deg (a vertical dive), where the Euler-angle rates are singular; |q| stays 1.
#[test]
fn quaternion_glider_handles_a_vertical_dive() {
    let (v, h) = report3d();
    let engines = TwinEngines::new(0.5, -0.5, 1.0).unwrap();
    let g = TwinGlider3d { vehicle: v, engines, hydro: h, rp2: 0.01 };
    let e = EulerZyx { phi: 0.0, theta: -89.9f64.to_radians(), psi: 0.0 };
    let mut y = SVector::<f64, NS_QUAT>::zeros();
    e.to_quaternion().write(&mut y.as_mut_slice()[3..7]);
    y[10] = 0.4;
    let fills = (0.9, 0.4);
    let sys = |_t: f64, y: &SVector<f64, NS_QUAT>| g.rhs::<UnitQuaternion<f64>, NS_QUAT>(y, fills);
    let mut worst: f64 = 0.0;
    let outs: Vec<f64> = (0..=60).map(f64::from).collect();
    Dop853::new(1e-10, 1e-12)
        .unwrap()
        .integrate(&sys, 0.0, &y, 60.0, &[], &outs, |_, _, y| {
            worst = worst.max((UnitQuaternion::read(&y.as_slice()[3..7]).norm_sq() - 1.0).abs());
        })
        .unwrap();
    // Normalisation term gain lambda = 1/s: drift is pulled back faster than rtol lets it grow.
    assert!(QUATERNION_GAIN > 0.0 && worst < 1e-9, "max | |q|^2 - 1 | = {worst:e}");
}

/// The four-stage 250-s example experiment.
fn report_run() -> (TwinEngineGlider<f64, QuadraticHydro>, FillTrajectory, SVector<f64, 6>) {
    let e = glider_model::example::four_stage();
    (e.glider, e.fills, e.y0)
}

/// Started in the vertical plane with no lateral input, the 6-DOF glider reproduces the planar
/// twin-engine trajectory: both integrated at rtol 1e-12 (errors ~1e-10), the states agree to
/// 1e-6 absolute over the 250-s run, and y, phi, psi, v2, Omega1, Omega3 stay exactly zero.
#[test]
fn six_dof_reduces_to_the_planar_model() {
    let (planar, fills, y0) = report_run();
    let (v3, h3) = report3d();
    let g3 = TwinGlider3d { vehicle: v3, engines: planar.engines, hydro: h3, rp2: 0.0 };
    let outs: Vec<f64> = (0..=2500).map(|k| k as f64 * 0.1).collect();
    let bp = fills.breakpoints();
    let integ = Dop853::new(1e-12, 1e-14).unwrap();
    let mut a = Vec::new();
    integ.integrate(&planar.system(&fills), 0.0, &y0, 250.0, &bp, &outs, |_, _, y| a.push(*y)).unwrap();
    let mut b: Vec<SVector<f64, NS_EULER>> = Vec::new();
    let sys = g3.system::<EulerZyx<f64>, _>(&fills);
    integ.integrate(&sys, 0.0, &from_planar(&y0, 0.0), 250.0, &bp, &outs, |_, _, y| b.push(*y)).unwrap();
    let mut worst: f64 = 0.0;
    for (p, s) in a.iter().zip(&b) {
        // planar x, z, theta, Omega2, v1, v3 <-> 6-DOF x, z, theta, Omega2, v1, v3.
        for (i, j) in [(0, 0), (1, 2), (2, 4), (3, 7), (4, 9), (5, 11)] {
            worst = worst.max((p[i] - s[j]).abs());
        }
        for j in [1, 3, 5, 6, 8, 10] {
            assert_eq!(s[j], 0.0, "lateral state {j} left the plane");
        }
    }
    assert!(worst < 1e-6, "max |planar - 6-DOF| = {worst:e}");
    // The run is not trivial: it dives tens of metres.
    assert!(a.last().unwrap()[1] > 30.0);
}

/// The steady spiral of the report's glider at rP2 = 1 cm is a fixed point of the 6-DOF
/// right-hand side in the turning frame: phi' = theta' = 0, Omega' = v' = 0 (to 1e-12) and
/// psi' = omega; the depth rate and horizontal speed match the solution; and the 6-DOF model
/// integrated from it stays on it (roll within 1e-6 rad after 200 s).
#[test]
fn steady_spiral_is_a_fixed_point() {
    let file = VehicleFile::report();
    let (v3, h3) = SixDofSection::resolve(&file);
    let engines = file.require_engines().unwrap();
    let s = steady_glide(&file.vehicle, &file.hydrodynamics, (-30f64).to_radians(), GlideSpec::Speed(0.4)).unwrap();
    let fills = twin_fills(&file.vehicle, &engines, &s).unwrap();
    for rp2 in [0.0, 0.005, 0.01, -0.01] {
        let g = TwinGlider3d { vehicle: v3, engines, hydro: h3, rp2 };
        let sp = steady_spiral(&g, fills, &s).unwrap();
        let y = sp.euler_state(0.3);
        let d = g.rhs::<EulerZyx<f64>, NS_EULER>(&y, fills);
        for i in [3, 4, 6, 7, 8, 9, 10, 11] {
            assert!(d[i].abs() < 1e-12, "rP2 = {rp2}: d[{i}] = {:e}", d[i]);
        }
        assert!((d[5] - sp.turn_rate).abs() < 1e-12);
        assert!((d[2] - sp.descent_rate).abs() < 1e-12);
        assert!((d[0].hypot(d[1]) - sp.horizontal_speed).abs() < 1e-12);
        if rp2 == 0.0 {
            // Wings level: the planar steady glide itself.
            assert!(sp.phi.abs() < 1e-12 && sp.turn_rate.abs() < 1e-12);
            assert!((sp.theta - s.theta).abs() < 1e-10 && (sp.speed - 0.4).abs() < 1e-10);
        } else {
            // Mass to starboard rolls to starboard; in this nose-down glide the gravity yaw
            // moment mbar g rP2 sin(theta) of the offset mass turns it to port (docs/six-dof.md).
            assert_eq!(sp.phi.signum(), rp2.signum());
            assert_eq!(sp.turn_rate.signum(), -rp2.signum());
            assert!(sp.turn_radius.is_finite() && sp.turn_radius > 1.0);
            // Mirror symmetry: -rP2 gives the mirrored spiral (independent Newton solve).
            let m = steady_spiral(&TwinGlider3d { rp2: -rp2, ..g }, fills, &s).unwrap();
            for (a, b) in [(sp.phi, -m.phi), (sp.turn_rate, -m.turn_rate), (sp.beta, -m.beta), (sp.theta, m.theta)] {
                assert!((a - b).abs() < 1e-10, "mirror: {a} vs {b}");
            }
            assert!((sp.turn_radius - m.turn_radius).abs() < 1e-6 * sp.turn_radius);
        }
    }
    let g = TwinGlider3d { vehicle: v3, engines, hydro: h3, rp2: 0.01 };
    let sp = steady_spiral(&g, fills, &s).unwrap();
    let sys = |_t: f64, y: &SVector<f64, NS_EULER>| g.rhs::<EulerZyx<f64>, NS_EULER>(y, fills);
    let (y1, _) = Dop853::new(1e-11, 1e-13)
        .unwrap()
        .integrate(&sys, 0.0, &sp.euler_state(0.0), 200.0, &[], &[], |_, _, _| {})
        .unwrap();
    assert!((y1[3] - sp.phi).abs() < 1e-6 && (y1[4] - sp.theta).abs() < 1e-6, "phi {} vs {}", y1[3], sp.phi);
    assert!((y1[5] - 200.0 * sp.turn_rate).abs() < 1e-5);
}

/// Absent [six_dof] gives the documented defaults; present keys override; bad keys are named.
#[test]
fn six_dof_section_defaults_and_errors() {
    let text = include_str!("../../../params/report-glider.toml");
    let f = VehicleFile::from_toml_str(text, "r.toml").unwrap();
    assert!(f.six_dof.is_none());
    let (v, h) = SixDofSection::resolve(&f);
    assert_eq!(v.added_mass_lateral, 70.0);
    assert_eq!((v.roll_inertia, v.yaw_inertia), (4.0, 11.0));
    assert_eq!(h.planar, QuadraticHydro::report());
    let f =
        VehicleFile::from_toml_str(&format!("{text}\n[six_dof]\nroll_inertia = 5.0\nk_r = -10.0\n"), "r.toml").unwrap();
    let (v, h) = SixDofSection::resolve(&f);
    assert_eq!((v.roll_inertia, h.k_r, v.yaw_inertia), (5.0, -10.0, 11.0));
    let e = VehicleFile::from_toml_str(&format!("{text}\n[six_dof]\nroll_inertia = -5.0\n"), "r.toml").unwrap_err();
    assert!(e.to_string().contains("six_dof.roll_inertia") && e.to_string().contains("> 0"), "{e}");
    let e = VehicleFile::from_toml_str(&format!("{text}\n[six_dof]\nrol_inertia = 5.0\n"), "r.toml").unwrap_err();
    assert!(e.to_string().contains("rol_inertia"), "{e}");
    // The round trip through TOML keeps the section.
    let f = VehicleFile::from_toml_str(&format!("{text}\n[six_dof]\nk_p = -1.0\n"), "r.toml").unwrap();
    let back = VehicleFile::from_toml_str(&f.to_toml_string(), "back.toml").unwrap();
    assert_eq!(back.six_dof, f.six_dof);
}
