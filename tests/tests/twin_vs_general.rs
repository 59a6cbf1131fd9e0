//! Cross-crate consistency: the twin-engine glider (ballast-actuator's equivalent movable mass
//! fed to glider-model's closed-form 3x3 solve) is the general Leonard-Graver model with the
//! equivalent mass rigidly attached; and a held steady glide stays steady when integrated.
use ballast_actuator::{FillTrajectory, TwinEngines};
use glider_model::general::{GeneralGlider, NS, idx};
use glider_model::integrate::{Dopri5, Integrator};
use glider_model::steady::{steady_glide, twin_fills};
use glider_model::{GlideSpec, QuadraticHydro, TwinEngineGlider, Vehicle};
use nalgebra::SVector;
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    /// At any state and fills, the general model driven by the momentum rates of a rigidly
    /// attached mass, u = mbar d/dt(v + Omega x r_P), has the twin model's accelerations.
    #[test]
    fn twin_model_is_the_general_model_with_a_rigid_mass(
        theta in -1.2f64..1.2, om in -0.2f64..0.2, v1 in 0.1f64..1.0, v3 in -0.2f64..0.2,
        fore in 0.0f64..1.0, aft in 0.0f64..1.0,
    ) {
        let (v, h) = (Vehicle::report(), QuadraticHydro::report());
        let engines = TwinEngines::new(0.5, -0.5, 1.0).unwrap();
        let twin = TwinEngineGlider { vehicle: v, engines, hydro: h };
        let y = SVector::<f64, 6>::from([0.0, 0.0, theta, om, v1, v3]);
        let d = twin.rhs(&y, (fore, aft));
        let (om_dot, v1_dot, v3_dot) = (d[3], d[4], d[5]);
        let eq = engines.equivalent(fore, aft, v.movable_mass);
        let (rp1, rp3, mbar) = (eq.rp1, v.movable_mass_z, v.movable_mass);
        let general = GeneralGlider { vehicle: v, hydro: h };
        let yg = SVector::<f64, NS>::from([
            0.0, 0.0, theta, om, v1, v3, rp1, rp3, mbar * (v1 + rp3 * om), mbar * (v3 - rp1 * om), eq.ballast,
        ]);
        let u1 = mbar * (v1_dot + rp3 * om_dot);
        let u3 = mbar * (v3_dot - rp1 * om_dot);
        let dg = general.rhs(&yg, [u1, u3, 0.0]);
        let tol = 1e-12;
        prop_assert!((dg[idx::OMEGA2] - om_dot).abs() < tol, "{} vs {}", dg[idx::OMEGA2], om_dot);
        prop_assert!((dg[idx::V1] - v1_dot).abs() < tol);
        prop_assert!((dg[idx::V3] - v3_dot).abs() < tol);
        // The mass does not move relative to the body.
        prop_assert!(dg[idx::RP1].abs() < tol && dg[idx::RP3].abs() < tol);
        for i in 0..3 {
            prop_assert!((dg[i] - d[i]).abs() < tol);
        }
    }
}

/// Holding the fills of the steady glide for 250 s keeps the glider on it (to the integrator's
/// accuracy), and it travels along the glide path.
#[test]
fn held_steady_glide_stays_steady() {
    let (v, h) = (Vehicle::report(), QuadraticHydro::report());
    let engines = TwinEngines::new(0.5, -0.5, 1.0).unwrap();
    let xi = (-30f64).to_radians();
    let s = steady_glide(&v, &h, xi, GlideSpec::Speed(0.4)).unwrap();
    let f0 = twin_fills(&v, &engines, &s).unwrap();
    let fills = FillTrajectory::constant(f0, 250.0);
    let g = TwinEngineGlider { vehicle: v, engines, hydro: h };
    let y0 = s.twin_state();
    let (y, _) = Dopri5::new(1e-10, 1e-12)
        .unwrap()
        .integrate(&g.system(&fills), 0.0, &y0, 250.0, &[], &[], |_, _, _| {})
        .unwrap();
    for i in 2..6 {
        assert!((y[i] - y0[i]).abs() < 1e-9, "state {i}: {} vs {}", y[i], y0[i]);
    }
    assert!((y[0] - 250.0 * 0.4 * xi.cos()).abs() < 1e-7);
    assert!((y[1] + 250.0 * 0.4 * xi.sin()).abs() < 1e-7);
}
