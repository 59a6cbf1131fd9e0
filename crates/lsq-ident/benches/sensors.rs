//! One output-error identification of the report's 250-s experiment from pitch, depth and
//! speed (1-s samples from t = 1 s, noise 2e-3 rad, 0.02 m, 0.01 m/s), trim start, depth
//! offset estimated: started at the truth (as in a Monte Carlo study) and from the wrong guess
//! k_l 110, k_d0 2.6, k_d 35, k_m -80; and from the guess with only the initial glide known.
use ballast_actuator::{Schedule, TwinEngines};
use criterion::{Criterion, criterion_group, criterion_main};
use glider_model::integrate::Dop853;
use glider_model::steady::{steady_glide, twin_fills};
use glider_model::{GlideSpec, QuadraticHydro, Vehicle};
use lsq_ident::{FaerSvd, IdentProblem, InitialState, ObservedData, OutputError, standard_normals};
use sensitivity::{Experiment, Sensors};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let (v, h) = (Vehicle::report(), QuadraticHydro::report());
    let engines = TwinEngines::new(0.5, -0.5, 1.0).unwrap();
    let s = steady_glide(&v, &h, (-30f64).to_radians(), GlideSpec::Speed(0.4)).unwrap();
    let f0 = twin_fills(&v, &engines, &s).unwrap();
    let sched = Schedule::from_csv_str(include_str!("../../../examples/pulses.csv"), 1.0, "pulses.csv").unwrap();
    let p = IdentProblem::new(v, h, engines, sched, s.twin_state(), f0, 250.0).unwrap();
    let sigma = [2e-3, 0.02, 0.01];
    let outputs: sensitivity::OutputSet = "theta,depth,speed".parse().unwrap();
    let t: Vec<f64> = (1..=250).map(f64::from).collect();
    let exp = Experiment::new(v, h, engines)
        .with_sensors(Sensors::new(outputs.clone(), &sigma).unwrap())
        .unwrap()
        .with_integrator(Dop853::new(1e-13, 1e-15).unwrap());
    let hist = exp.history(&p.schedule, &p.y0, f0, 250.0, &t).unwrap();
    let z = standard_normals(1, 3 * t.len());
    let y = hist.iter().enumerate().map(|(k, h)| (0..3).map(|j| h.outputs[j] + sigma[j] * z[3 * k + j]).collect());
    let data = ObservedData::new(outputs, t, y.collect()).unwrap();
    let oe = OutputError { initial: InitialState::Trim, ..OutputError::default() };
    let solver = FaerSvd::new();
    let at_truth = [(p.clone(), data.clone())];
    c.bench_function("output_error_250s_theta_depth_speed_trim", |b| {
        b.iter(|| oe.identify_observed(black_box(&at_truth), &solver).unwrap())
    });
    let guess = QuadraticHydro { k_l: 110.0, k_d0: 2.6, k_d: 35.0, k_m: -80.0, ..h };
    let from_guess = [(p.with_hydro(guess), data)];
    c.bench_function("output_error_250s_theta_depth_speed_trim_from_guess", |b| {
        b.iter(|| oe.identify_observed(black_box(&from_guess), &solver).unwrap())
    });
    // Only the glide known: the fills follow the coefficients (dual-number propagation).
    let glide = OutputError { trim_glide: Some(((-30f64).to_radians(), 0.4)), ..oe };
    c.bench_function("output_error_250s_theta_depth_speed_trim_of_the_glide_from_guess", |b| {
        b.iter(|| glide.identify_observed(black_box(&from_guess), &solver).unwrap())
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
