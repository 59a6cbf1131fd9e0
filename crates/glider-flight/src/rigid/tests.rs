//! Invariants of the rigid-body Slocum model: energy without dissipation, the trim as a fixed
//! point that flies the steady model's glide, the static moment balance, and every sensitivity
//! against central differences of independent runs.
use super::equations::{Coefs, Drive, NS, Q, THETA, V1, V3, Z};
use super::flight::{Logged, Plan, fly, fly_dyn};
use super::trim::trim;
use super::vehicle::{RigidParam, SlocumVehicle};
use crate::model::{FlightInput, FlightParam, G, steady_flight};
use crate::ode::Integration;
use num_dual::DualSVec64;

fn comet() -> SlocumVehicle {
    SlocumVehicle::comet()
}

fn dive() -> Drive {
    Drive { dv: -230e-6, xb: 0.0094, rho: 1006.0, pressure_pa: 2.0e5 }
}

fn climb() -> Drive {
    Drive { dv: 230e-6, xb: 0.0016, rho: 1006.0, pressure_pa: 2.0e5 }
}

/// A vehicle with hydrodynamic forces and moments switched off and neutral, incompressible
/// buoyancy (for the drive `d`).
fn conservative(d: &Drive) -> Coefs<f64> {
    let v = comet();
    let mut c: Coefs<f64> = Coefs::of(&v, &[], |x, _| x);
    c.cd0 = 0.0;
    c.cd1 = 0.0;
    c.a_total = 0.0;
    c.cm0 = 0.0;
    c.cm_alpha = 0.0;
    c.cmq = 0.0;
    c.epsilon = 0.0;
    c.vg = c.mg / d.rho;
    c
}

fn rk4(c: &Coefs<f64>, d: &Drive, y: [f64; NS], h: f64) -> [f64; NS] {
    let add = |a: [f64; NS], k: [f64; NS], s: f64| std::array::from_fn(|i| a[i] + s * k[i]);
    let k1 = c.rhs(d, &y);
    let k2 = c.rhs(d, &add(y, k1, 0.5 * h));
    let k3 = c.rhs(d, &add(y, k2, 0.5 * h));
    let k4 = c.rhs(d, &add(y, k3, h));
    std::array::from_fn(|i| y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
}

/// Without drag, lift, hydrodynamic moments and net buoyancy, the kinetic energy
/// 1/2 v^T M v (body and added masses, the CG offset coupling) plus the potential
/// m g (x_G sin theta - z_G cos theta) is conserved: the Kirchhoff terms, the Munk moment and
/// the gravity moment are consistent with each other.
#[test]
fn energy_is_conserved_without_dissipation() {
    let d = Drive { dv: 0.0, xb: 0.02, rho: 1010.0, pressure_pa: 0.0 };
    let c = conservative(&d);
    let m = c.mg;
    let xg = c.battery_mass * (c.battery_offset + d.xb) / m;
    let zg = c.gm;
    let energy = |y: &[f64; NS]| {
        let (v1, v3, q, th) = (y[V1], y[V3], y[Q], y[THETA]);
        let t = 0.5 * ((m + c.m1f) * v1 * v1 + (m + c.m3f) * v3 * v3 + c.inertia * q * q) + m * zg * v1 * q
            - m * xg * v3 * q;
        t + m * G * (xg * th.sin() - zg * th.cos())
    };
    let mut y = [0.3, 0.05, 0.1, -0.4, 10.0];
    let e0 = energy(&y);
    let mut drift: f64 = 0.0;
    for _ in 0..20_000 {
        y = rk4(&c, &d, y, 0.005);
        drift = drift.max((energy(&y) - e0).abs());
    }
    assert!(drift < 1e-9 * e0.abs().max(1.0), "energy drift {drift:e} of {e0}");
    // The motion is not trivial: the pitch swung through a wide range.
    assert!(y[THETA].abs() > 1e-3);
}

/// The trim is a fixed point of the equations, and its speed and angle of attack are the steady
/// model's at the trim pitch (the same forces balance).
#[test]
fn the_trim_is_the_steady_glide() {
    let v = comet();
    for d in [dive(), climb()] {
        let t = trim(&v, &d, &[]).expect("trims");
        let c: Coefs<f64> = Coefs::of(&v, &[], |x, _| x);
        let y = [t.x[0], t.x[1], 0.0, t.x[2], 0.0];
        let f = c.rhs(&d, &y);
        for k in [V1, V3, Q, THETA] {
            assert!(f[k].abs() < 1e-10, "d/dt state {k} = {:e}", f[k]);
        }
        let s = steady_flight(
            &v.flight,
            &FlightInput { pitch: t.x[2], rho: d.rho, pressure_pa: d.pressure_pa, dv_m3: d.dv },
        );
        let speed = t.x[0].hypot(t.x[1]);
        assert!((speed - s.speed).abs() < 1e-9, "{speed} vs {}", s.speed);
        assert!((t.x[1].atan2(t.x[0]) + s.alpha).abs() < 1e-9);
        assert!(if d.dv < 0.0 { t.x[2] < -0.2 && f[Z] > 0.0 } else { t.x[2] > 0.2 && f[Z] < 0.0 });
    }
}

/// With no hydrodynamic moment and equal added masses (no Munk moment), the trim pitch is the
/// static moment balance tan(theta) = (rho x_p dV - m_b (x_b0 + x_b)) / (m_g z_G) exactly.
#[test]
fn the_trim_pitch_is_the_static_balance_without_hydrodynamic_moments() {
    let mut v = comet();
    (v.cm0, v.cm_alpha) = (0.0, 0.0);
    v.added.normal = v.added.axial;
    for d in [dive(), climb()] {
        let t = trim(&v, &d, &[]).expect("trims");
        let tan = (d.rho * v.pump_lever * d.dv - v.battery_mass * (v.battery_offset + d.xb)) / (v.flight.mg * v.gm);
        assert!((t.x[2].tan() - tan).abs() < 1e-10, "{} vs {tan}", t.x[2].tan());
    }
}

/// The trim's parameter derivatives (implicit-function theorem) against central differences.
#[test]
fn trim_derivatives_match_central_differences() {
    let mut v = comet();
    (v.cm0, v.cm_alpha) = (0.01, -0.3);
    let wrt = RigidParam::ALL;
    for d in [dive(), climb()] {
        let t = trim(&v, &d, &wrt).expect("trims");
        for (j, &q) in wrt.iter().enumerate() {
            let h = step(v.get(q), 1e-6);
            let at = |s: f64| trim(&v.with(q, v.get(q) + s * h).unwrap(), &d, &[]).unwrap().x;
            let (p, m) = (at(1.0), at(-1.0));
            for k in 0..3 {
                let fd = (p[k] - m[k]) / (2.0 * h);
                let tol = 1e-6 * fd.abs().max(1e-3 * t.x[k].abs().max(0.01));
                assert!((t.dx[j][k] - fd).abs() <= tol, "{q} x{k}: {} vs {fd}", t.dx[j][k]);
            }
        }
    }
}

/// A central-difference step of `rel` relative to `value` (absolute where it is zero).
fn step(value: f64, rel: f64) -> f64 {
    if value == 0.0 { rel } else { rel * value.abs() }
}

/// The size of a parameter on a Slocum. For eps it is 1000 times larger: eps p is 1e-4 of one,
/// and a smaller step would be lost in the rounding of 1 - eps p.
fn typical(q: RigidParam) -> f64 {
    match q {
        RigidParam::Flight(f) => match f {
            FlightParam::Cd0 => 0.15,
            FlightParam::Cd1 => 10.0,
            FlightParam::Ah => 4.0,
            FlightParam::Mg => 70.0,
            FlightParam::Vg => 0.07,
            _ => 5e-7,
        },
        RigidParam::Cm0 => 0.05,
        RigidParam::CmAlpha | RigidParam::Cmq => 0.5,
        RigidParam::Gm => 0.007,
        RigidParam::BatteryOffset => 0.005,
        RigidParam::PumpLever => 0.7,
        RigidParam::PitchInertia => 11.0,
    }
}

/// A synthetic stretch: a dive, the pump and battery moving at an inflection, a climb, with a
/// density gradient.
fn synthetic() -> Logged {
    let mut time_s = Vec::new();
    let mut drive = Vec::new();
    let mut depth_m = Vec::new();
    for i in 0..400 {
        let t = i as f64;
        time_s.push(1.5e9 + t);
        let s = ((t - 200.0) / 15.0).clamp(-1.0, 1.0); // the inflection over 30 s
        let z = 2.0 + 0.18 * (200.0 - (t - 200.0).abs());
        drive.push(Drive { dv: 230e-6 * s, xb: 0.0055 - 0.0039 * s, rho: 1004.0 + 0.08 * z, pressure_pa: z * 1e4 });
        depth_m.push(z);
    }
    Logged { time_s, drive, pressure_dbar: depth_m.clone(), depth_m }
}

/// The sensitivities of pitch, depth and speed in every parameter, integrated with the flight,
/// against central differences of independent flights: exact at fixed steps (RK4), and within
/// the tolerance of the adaptive integrator.
#[test]
fn flight_sensitivities_match_central_differences() {
    let mut v = comet();
    (v.cm0, v.cm_alpha) = (0.01, -0.3);
    let log = synthetic();
    let fitted: Vec<bool> = log.pressure_dbar.iter().map(|d| (10.0..=30.0).contains(d)).collect();
    let plan = Plan::new(&log, 0.5, &fitted);
    assert_eq!(plan.stretches, vec![0..400]);
    let wrt = RigidParam::ALL;
    // Steps of 1e-6 of each parameter's typical size keep the truncation (the depth's response
    // to m_g is strongly curved: the speed goes with the square root of a net buoyancy of about
    // 2 N) and the rounding of the differences below 1e-7. The adaptive integrator's step sequence changes with the parameter, which
    // adds jumps of its tolerance divided by the step to the differences.
    for (integration, rel) in
        [(Integration::Rk4 { dt: 0.25 }, 1e-6), (Integration::Adaptive { rtol: 1e-12, atol: 1e-14 }, 1e-4)]
    {
        let flown = fly::<DualSVec64<13>>(&v, &log, &plan, &wrt, integration).unwrap();
        for (j, &q) in wrt.iter().enumerate() {
            let h = 1e-6 * typical(q);
            let at = |s: f64| fly_dyn(&v.with(q, v.get(q) + s * h).unwrap(), &log, &plan, &[], integration).unwrap();
            let (p, m) = (at(1.0), at(-1.0));
            for i in [50, 150, 199, 215, 260, 399] {
                let (yp, ym) = (p.state[i].unwrap(), m.state[i].unwrap());
                for k in [THETA, Z, V1, V3] {
                    let fd = (yp[k] - ym[k]) / (2.0 * h);
                    let exact = flown.state_sens(i, k)[j];
                    let scale = flown.state[i].unwrap()[k].abs().max(0.05) * 1e-3;
                    assert!(
                        (exact - fd).abs() <= rel * fd.abs() + 1e-8 * scale.max(1.0) + rel * scale,
                        "{integration:?} {q} state {k} at {i}: {exact:e} vs {fd:e}"
                    );
                }
            }
        }
    }
}
