//! Identification from measurements made by a separately written model: the report's
//! twin-engine glider written out here from its equations (docs/model.md, "The general
//! vertical-plane glider" and "The report's glider": the brackets b of the general model at
//! u = 0 with the equivalent mass rigidly attached, `PP = mbar (v + Omega x r_P)`, and the 3x3
//! system A accel = b solved by LU), with the report's numbers typed in from the table of that
//! page, integrated by a fixed-step classical Runge-Kutta method (steps of at most 0.01 s
//! that land on every sample and every kink of the fills). Nothing of `glider_model`'s
//! dynamics, parameters or integrators is used; only the exact piecewise-linear fills
//! (`ballast_actuator`, checked against hand values in its own tests) and the steady glide
//! the run starts from (checked here to be an equilibrium of this model).
//!
//! So a wrong term in the library's right-hand side, mass properties or integrator cannot
//! cancel between the data and the fit, as it can when both come from the same code.
mod common;
use common::*;
use lsq_ident::{Measurements, NalgebraSvd, OutputError};
use nalgebra::{Matrix3, Vector3};

/// The report's numbers (docs/model.md, "The report's numbers").
const M_F1: f64 = 5.0;
const M_F3: f64 = 70.0;
const M_H: f64 = 40.0;
const MBAR: f64 = 9.0;
const M_DISPLACED: f64 = 50.0;
const J2: f64 = 12.0;
const RP3: f64 = 0.05;
const G: f64 = 9.81;
const R_FORE: f64 = 0.5;
const R_AFT: f64 = -0.5;
const K: [f64; 6] = [0.0, 132.5, 2.15, 25.0, 0.0, -100.0];

/// `d/dt (x, z, theta, Omega2, v1, v3)` with the engines holding `fills` (kg).
fn rhs(y: &[f64; 6], fills: (f64, f64)) -> [f64; 6] {
    let [_, _, theta, om, v1, v3] = *y;
    let mb = fills.0 + fills.1;
    let rp1 = (fills.0 * R_FORE + fills.1 * R_AFT) / MBAR;
    let ms = M_H + mb;
    let (m1, m3, m0) = (ms + M_F1, ms + M_F3, ms + MBAR - M_DISPLACED);
    let (pp1, pp3) = (MBAR * (v1 + RP3 * om), MBAR * (v3 - rp1 * om));
    let (vsq, alpha) = (v1 * v1 + v3 * v3, v3.atan2(v1));
    let lift = (K[0] + K[1] * alpha) * vsq;
    let drag = (K[2] + K[3] * alpha * alpha) * vsq;
    let moment = (K[4] + K[5] * alpha) * vsq;
    let (st, ct) = theta.sin_cos();
    let (sa, ca) = alpha.sin_cos();
    let b = Vector3::new(
        (m3 - m1) * v1 * v3 - (rp1 * pp1 + RP3 * pp3) * om - MBAR * G * (rp1 * ct + RP3 * st) + moment,
        -m3 * v3 * om - pp3 * om - m0 * G * st + lift * sa - drag * ca,
        m1 * v1 * om + pp1 * om + m0 * G * ct - lift * ca - drag * sa,
    );
    let a = Matrix3::new(
        J2 + MBAR * (rp1 * rp1 + RP3 * RP3),
        MBAR * RP3,
        -MBAR * rp1,
        MBAR * RP3,
        m1 + MBAR,
        0.0,
        -MBAR * rp1,
        0.0,
        m3 + MBAR,
    );
    let acc = a.lu().solve(&b).expect("the mass matrix is positive definite");
    [v1 * ct + v3 * st, -v1 * st + v3 * ct, om, acc[0], acc[1], acc[2]]
}

/// Classical RK4 from `y0` at t = 0 through `stops` (sorted: samples and kinks), with equal
/// steps of at most `h` between consecutive stops; the state at each stop.
fn rk4(y0: [f64; 6], stops: &[f64], h: f64, fills: &ballast_actuator::FillTrajectory) -> Vec<[f64; 6]> {
    let add = |y: &[f64; 6], k: &[f64; 6], s: f64| -> [f64; 6] { std::array::from_fn(|i| y[i] + s * k[i]) };
    let (mut t, mut y) = (0.0, y0);
    let mut out = Vec::with_capacity(stops.len());
    for &stop in stops {
        let n = ((stop - t) / h).ceil().max(1.0) as usize;
        let dt = (stop - t) / n as f64;
        for _ in 0..n {
            let k1 = rhs(&y, fills.fills(t));
            let k2 = rhs(&add(&y, &k1, dt / 2.0), fills.fills(t + dt / 2.0));
            let k3 = rhs(&add(&y, &k2, dt / 2.0), fills.fills(t + dt / 2.0));
            let k4 = rhs(&add(&y, &k3, dt), fills.fills(t + dt));
            y = std::array::from_fn(|i| y[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
            t += dt;
        }
        t = stop;
        out.push(y);
    }
    out
}

/// The measurements (Omega2, v1, v3 every second over 250 s) of the separately written model
/// under the report's four-stage schedule.
fn independent_measurements(h: f64) -> Measurements {
    let p = problem();
    let fills = p.fills().unwrap();
    let samples = times(1.0);
    let mut stops: Vec<f64> =
        samples.iter().copied().chain(fills.breakpoints().into_iter().filter(|&t| t > 0.0)).collect();
    stops.sort_by(f64::total_cmp);
    stops.dedup_by(|a, b| (*a - *b).abs() < 1e-12);
    let states = rk4(p.y0.into(), &stops, h, &fills);
    let y = samples
        .iter()
        .map(|&t| {
            let k = stops.iter().position(|&s| (s - t).abs() < 1e-12).unwrap();
            [states[k][3], states[k][4], states[k][5]]
        })
        .collect();
    Measurements::new(samples, y).unwrap()
}

/// The report's steady glide is an equilibrium of the separately written model (to 1e-12 of
/// the gravity term g / m1), its RK4 solution converges at fourth order (halving the step
/// divides the change by ~16: observed 17) and the library's simulation agrees with it to
/// 1e-10 m/s, rad/s (observed 3e-12; the RK4 solution at 0.01 s is within ~3e-12 of its limit).
#[test]
fn the_separately_written_model_agrees_with_the_library() {
    let p = problem();
    let f = rhs(&p.y0.into(), p.fills0);
    for (i, fi) in f.iter().enumerate().skip(3) {
        assert!(fi.abs() < 1e-12 * G, "steady glide: d/dt y[{i}] = {fi:e}");
    }
    let (coarse, fine, finer) =
        (independent_measurements(0.04), independent_measurements(0.02), independent_measurements(0.01));
    let diff = |a: &Measurements, b: &Measurements| {
        a.y.iter().zip(&b.y).flat_map(|(x, y)| (0..3).map(move |j| (x[j] - y[j]).abs())).fold(0.0, f64::max)
    };
    let (d1, d2) = (diff(&coarse, &finer), diff(&fine, &finer));
    assert!(d1 / d2 > 10.0 && d1 / d2 < 20.0, "RK4 order: changes {d1:e}, {d2:e}");
    let (lib, _) = clean(&p, &times(1.0));
    let d = diff(&lib, &finer);
    eprintln!("RK4 changes {d1:e} (0.04 s), {d2:e} (0.02 s) against 0.01 s; library vs RK4 {d:e}");
    assert!(d < 1e-10, "library vs separately written model: {d:e} (RK4 step change {d2:e})");
}

/// Output error fitted to the separately written model's measurements, from 20 % off every
/// coefficient, recovers the truth to 1e-8 of max(|K|, 1) (observed 8e-10 at most, for K_D):
/// the data's error (RK4 at 0.01 s, ~3e-12) is far below what a wrong term in either model
/// would leave.
#[test]
fn output_error_recovers_the_truth_from_independent_measurements() {
    let p = problem();
    let data = independent_measurements(0.01);
    let k = truth();
    assert_eq!(k, K, "the typed-in coefficients are the report's");
    let start = twenty_percent_off();
    let id = OutputError::default().identify(&p.with_hydro(start), &data, &NalgebraSvd::new()).unwrap();
    assert!(id.converged, "{id:?}");
    for (x, k) in id.estimate.iter().zip(k) {
        eprintln!("{x} vs {k}: {:e}", scaled_error(*x, k));
        assert!(scaled_error(*x, k) < 1e-8, "{x} vs {k}: {:e}", scaled_error(*x, k));
    }
}
