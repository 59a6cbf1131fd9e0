//! Property tests of the model invariants that the vertical-plane
//! model must satisfy.
use approx::assert_relative_eq;
use ballast_actuator::{FillTrajectory, TwinEngines};
use glider_model::general::{GeneralGlider, NS, idx};
use glider_model::integrate::{Dop853, Dopri5, Integrator, Rk4};
use glider_model::steady::steady_glide;
use glider_model::{GlideSpec, QuadraticHydro, TwinEngineGlider, Vehicle};
use nalgebra::SVector;
use num_dual::DualSVec64;
use proptest::prelude::*;

fn free_glider<T: glider_model::Scalar>(v: Vehicle<T>) -> GeneralGlider<T, QuadraticHydro<T>> {
    let z = T::from(0.0);
    let hydro = QuadraticHydro { k_l0: z, k_l: z, k_d0: z, k_d: z, k_m0: z, k_m: z, k_omega2: z };
    GeneralGlider { vehicle: Vehicle { gravity: z, ..v }, hydro }
}

/// Controls of a free internal mass: no force on it, `u = P_P x Omega`.
fn free_controls<T: glider_model::Scalar>(y: &SVector<T, NS>) -> [T; 3] {
    [-y[idx::PP3] * y[idx::OMEGA2], y[idx::PP1] * y[idx::OMEGA2], T::from(0.0)]
}

fn state_strategy() -> impl Strategy<Value = SVector<f64, NS>> {
    (
        -1.5f64..1.5,
        -0.5f64..0.5,
        0.2f64..1.0,
        -0.3f64..0.3,
        -0.3f64..0.3,
        -0.1f64..0.1,
        -3.0f64..3.0,
        -3.0f64..3.0,
        0.5f64..1.5,
    )
        .prop_map(|(th, om, v1, v3, rp1, rp3, pp1, pp3, mb)| {
            SVector::<f64, NS>::from([0.0, 0.0, th, om, v1, v3, rp1, rp3, pp1, pp3, mb])
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// dT/dt of the free glider, computed exactly by a dual number along the right-hand side,
    /// vanishes; without the (Omega x r_P) x P_P torque it would be (rP1 PP1 + rP3 PP3) Omega2^2.
    #[test]
    fn free_glider_energy_rate_vanishes(y in state_strategy()) {
        let g = free_glider(Vehicle::report());
        let f = g.rhs(&y, free_controls(&y));
        // dT/dt = grad T . f, by a directional dual derivative.
        let gd = free_glider(Vehicle::report().cast::<num_dual::Dual64>());
        let yd: SVector<num_dual::Dual64, NS> = SVector::from_fn(|i, _| num_dual::Dual64::new(y[i], f[i]));
        let rate = gd.kinetic_energy(&yd).eps;
        let scale = g.kinetic_energy(&y);
        prop_assert!(rate.abs() <= 1e-12 * scale.max(1.0), "dT/dt = {rate}");
        // The omitted torque changes Omega2' by (rP1 PP1 + rP3 PP3) Omega2 / J2 and T' by that times J2 Omega2.
        let missing = (y[idx::RP1] * y[idx::PP1] + y[idx::RP3] * y[idx::PP3]) * y[idx::OMEGA2].powi(2);
        prop_assume!(missing.abs() > 1e-6);
        prop_assert!((rate + missing).abs() > 0.5 * missing.abs());
    }

    /// Integrated over 60 s, the free glider keeps its kinetic energy to integrator accuracy.
    #[test]
    fn free_glider_conserves_energy(y0 in state_strategy()) {
        let g = free_glider(Vehicle::report());
        let sys = |_t: f64, y: &SVector<f64, NS>| g.rhs(y, free_controls(y));
        let (y1, _) = Dopri5::new(1e-11, 1e-13).unwrap().integrate(&sys, 0.0, &y0, 60.0, &[], &[], |_, _, _| {}).unwrap();
        let (e0, e1) = (g.kinetic_energy(&y0), g.kinetic_energy(&y1));
        prop_assert!(((e1 - e0) / e0).abs() < 1e-8, "E0 = {e0}, E1 = {e1}");
    }

    /// The steady glide is an equilibrium of the general model and of the twin-engine model.
    #[test]
    fn steady_glide_is_an_equilibrium(xi_deg in prop_oneof![-60.0f64..-8.0, 8.0f64..60.0], speed in 0.1f64..1.0) {
        let (v, h) = (Vehicle::report(), QuadraticHydro::report());
        let s = steady_glide(&v, &h, xi_deg.to_radians(), GlideSpec::Speed(speed)).unwrap();
        let g = GeneralGlider { vehicle: v, hydro: h };
        let y = s.general_state(v.movable_mass_z);
        let d = g.rhs(&y, [0.0; 3]);
        for i in 2..NS {
            prop_assert!(d[i].abs() < 1e-12, "general d[{i}] = {}", d[i]);
        }
        // The algebra of the equilibrium holds for any fills; whether real engines can hold
        // them (0..=capacity) is a separate check, so take the raw fills here.
        let engines = TwinEngines::new(0.5, -0.5, 1.0).unwrap();
        let fills = engines.fills_for(s.ballast_mass, s.rp1, v.movable_mass);
        let tw = TwinEngineGlider { vehicle: v, engines, hydro: h };
        let d = tw.rhs(&s.twin_state(), fills);
        for i in 2..6 {
            prop_assert!(d[i].abs() < 1e-12, "twin d[{i}] = {}", d[i]);
        }
        prop_assert!((d[0] - speed * xi_deg.to_radians().cos()).abs() < 1e-12);
        prop_assert!((d[1] + speed * xi_deg.to_radians().sin()).abs() < 1e-12);
    }

    /// The right-hand side in dual numbers has the f64 value and the finite-difference slope.
    #[test]
    fn dual_rhs_matches_f64(xi_deg in -50.0f64..-10.0, dth in -0.2f64..0.2, dom in -0.05f64..0.05) {
        let (v, h) = (Vehicle::report(), QuadraticHydro::report());
        let s = steady_glide(&v, &h, xi_deg.to_radians(), GlideSpec::Speed(0.4)).unwrap();
        let engines = TwinEngines::new(0.5, -0.5, 1.0).unwrap();
        let mut y = s.twin_state();
        y[2] += dth;
        y[3] += dom;
        let g = TwinEngineGlider { vehicle: v, engines, hydro: h };
        let fills = (0.6, 0.4);
        let f = g.rhs(&y, fills);
        let mut hd = h.cast::<DualSVec64<1>>();
        hd.k_m = hd.k_m.derivative(0);
        let gd = TwinEngineGlider { vehicle: v.cast::<DualSVec64<1>>(), engines, hydro: hd };
        let fd = gd.rhs(&y.map(DualSVec64::<1>::from_re), (fills.0.into(), fills.1.into()));
        let eps = 1e-4;
        let mut hp = h;
        hp.k_m += eps;
        let mut hm = h;
        hm.k_m -= eps;
        let fp = TwinEngineGlider { hydro: hp, ..g }.rhs(&y, fills);
        let fm = TwinEngineGlider { hydro: hm, ..g }.rhs(&y, fills);
        for i in 0..6 {
            prop_assert!((fd[i].re - f[i]).abs() <= 1e-15 * f[i].abs().max(1.0));
            let fdiff = (fp[i] - fm[i]) / (2.0 * eps);
            let ad = fd[i].eps.unwrap_generic(nalgebra::Const::<1>, nalgebra::U1)[0];
            // Central differences with step 1e-4 on K_M = -100: truncation ~ h^2 f''' is below
            // 1e-9 relative; round-off ~ 1e-16 |f| / h stays below 1e-11 absolute.
            prop_assert!((ad - fdiff).abs() <= 1e-7 * ad.abs() + 1e-10, "i = {i}: {ad} vs {fdiff}");
        }
    }
}

/// Independent check of the steady-glide formulas: solve Omega2' = v1' = v3' = 0 of the general
/// right-hand side for (alpha, m0, rP1) by Newton's method from a crude guess.
#[test]
fn steady_formulas_agree_with_a_numerical_equilibrium() {
    let (v, h) = (Vehicle::report(), QuadraticHydro::report());
    let g = GeneralGlider { vehicle: v, hydro: h };
    for (xi_deg, speed) in [(-30.0, 0.4), (-15.0, 0.3), (-45.0, 0.6), (25.0, 0.35), (-8.0, 0.5)] {
        let xi: f64 = f64::to_radians(xi_deg);
        let residual = |p: [f64; 3]| {
            let (alpha, m0, rp1) = (p[0], p[1], p[2]);
            let (v1, v3) = (speed * alpha.cos(), speed * alpha.sin());
            let y = SVector::<f64, NS>::from([
                0.0,
                0.0,
                xi + alpha,
                0.0,
                v1,
                v3,
                rp1,
                v.movable_mass_z,
                v.movable_mass * v1,
                v.movable_mass * v3,
                v.neutral_ballast() + m0,
            ]);
            let d = g.rhs(&y, [0.0; 3]);
            [d[idx::OMEGA2], d[idx::V1], d[idx::V3]]
        };
        let mut p = [0.1f64.copysign(-xi), 0.05f64.copysign(-xi), 0.0];
        for _ in 0..50 {
            let r = residual(p);
            let mut jac = nalgebra::Matrix3::<f64>::zeros();
            for j in 0..3 {
                let mut q = p;
                let e = 1e-7;
                q[j] += e;
                let rq = residual(q);
                for i in 0..3 {
                    jac[(i, j)] = (rq[i] - r[i]) / e;
                }
            }
            let step = jac.lu().solve(&nalgebra::Vector3::from(r)).unwrap();
            for j in 0..3 {
                p[j] -= step[j];
            }
        }
        let s = steady_glide(&v, &h, xi, GlideSpec::Speed(speed)).unwrap();
        assert_relative_eq!(p[0], s.alpha, epsilon = 1e-10);
        assert_relative_eq!(p[1], s.excess_mass, epsilon = 1e-10);
        assert_relative_eq!(p[2], s.rp1, epsilon = 1e-10);
    }
}

/// The four-stage 250-s example experiment.
fn report_run() -> (TwinEngineGlider<f64, QuadraticHydro>, FillTrajectory, SVector<f64, 6>) {
    let e = glider_model::example::four_stage();
    (e.glider, e.fills, e.y0)
}

/// RK4 converges at fourth order to the adaptive solution; the adaptive solutions (Dopri5 and
/// Dop853) at the default tolerances are within 1e-6 of each output's range of a tight
/// reference.
#[test]
fn rk4_and_dopri5_converge_to_each_other() {
    let (g, fills, y0) = report_run();
    let sys = g.system(&fills);
    let bp = fills.breakpoints();
    let outs: Vec<f64> = (0..=250).map(|k| k as f64).collect();
    let collect = |integ: &dyn Fn(&mut Vec<SVector<f64, 6>>)| {
        let mut v = Vec::new();
        integ(&mut v);
        v
    };
    let reference = collect(&|v| {
        Dopri5::new(1e-12, 1e-14).unwrap().integrate(&sys, 0.0, &y0, 250.0, &bp, &outs, |_, _, y| v.push(*y)).unwrap();
    });
    let default = collect(&|v| {
        Dopri5::new(1e-8, 1e-9).unwrap().integrate(&sys, 0.0, &y0, 250.0, &bp, &outs, |_, _, y| v.push(*y)).unwrap();
    });
    let default853 = collect(&|v| {
        Dop853::new(1e-8, 1e-9).unwrap().integrate(&sys, 0.0, &y0, 250.0, &bp, &outs, |_, _, y| v.push(*y)).unwrap();
    });
    // Outputs (Omega2, v1, v3) and theta: relative to each output's range over the run.
    for i in 2..6 {
        let range = reference.iter().map(|y| y[i].abs()).fold(0.0, f64::max);
        for (name, run) in [("dopri5", &default), ("dop853", &default853)] {
            let err = reference.iter().zip(run).map(|(a, b)| (a[i] - b[i]).abs()).fold(0.0, f64::max);
            assert!(err <= 1e-6 * range, "{name} state {i}: error {err} vs range {range}");
        }
    }
    let rk4_err = |h: f64| {
        let mut v = Vec::new();
        Rk4::new(h).unwrap().integrate(&sys, 0.0, &y0, 250.0, &bp, &outs, |_, _, y| v.push(*y)).unwrap();
        reference.iter().zip(&v).map(|(a, b)| (a[4] - b[4]).abs()).fold(0.0, f64::max)
    };
    let (e1, e2) = (rk4_err(0.5), rk4_err(0.25));
    let order = (e1 / e2).log2();
    assert!((3.5..4.5).contains(&order), "RK4 observed order {order} ({e1:e} -> {e2:e})");
}

/// The report's initial condition: V = 0.4 m/s at xi = -30 deg gives alpha = 1.6254 deg (the
/// report prints 1.62), and theta = xi + alpha = -28.37 deg: the report's -27.43 deg is
/// inconsistent with its own alpha and xi.
#[test]
fn report_initial_condition() {
    let s = steady_glide(&Vehicle::report(), &QuadraticHydro::report(), (-30f64).to_radians(), GlideSpec::Speed(0.4))
        .unwrap();
    assert!((s.alpha.to_degrees() - 1.62).abs() < 0.01, "alpha = {}", s.alpha.to_degrees());
    assert!((s.theta.to_degrees() + 27.43).abs() > 0.9);
    assert!((s.theta.to_degrees() + 28.37).abs() < 0.005, "theta = {}", s.theta.to_degrees());
}
