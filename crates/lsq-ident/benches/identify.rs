//! Identification throughput: one output-error identification of the report's 250-s
//! experiment (1-s samples, default noise, started at the truth as in a Monte Carlo study),
//! one equation-error identification of the same data, and a Monte Carlo batch of 100
//! output-error identifications on all cores (times 10 for a 1000-run study).
use ballast_actuator::{Schedule, TwinEngines};
use criterion::{Criterion, criterion_group, criterion_main};
use glider_model::steady::{steady_glide, twin_fills};
use glider_model::{GlideSpec, QuadraticHydro, Vehicle};
use lsq_ident::{EquationError, FaerSvd, IdentProblem, Measurements, Method, MonteCarlo, OutputError, add_noise};
use sensitivity::NoiseModel;
use std::hint::black_box;

fn problem() -> IdentProblem {
    let (v, h) = (Vehicle::report(), QuadraticHydro::report());
    let engines = TwinEngines::new(0.5, -0.5, 1.0).unwrap();
    let s = steady_glide(&v, &h, (-30f64).to_radians(), GlideSpec::Speed(0.4)).unwrap();
    let f0 = twin_fills(&v, &engines, &s).unwrap();
    let sched = Schedule::from_csv_str(include_str!("../../../examples/pulses.csv"), 1.0, "pulses.csv").unwrap();
    IdentProblem::new(v, h, engines, sched, s.twin_state(), f0, 250.0).unwrap()
}

fn bench(c: &mut Criterion) {
    let p = problem();
    let times: Vec<f64> = (1..=250).map(f64::from).collect();
    let (y, _) = p.simulate(&QuadraticHydro::report(), &times, 1e-13, 1e-15).unwrap();
    let clean = Measurements::new(times, y).unwrap();
    let noisy = clean.with_outputs(add_noise(&clean.y, &NoiseModel::default(), 1));
    let solver = FaerSvd::new();
    let oe = OutputError::default();
    c.bench_function("output_error_250s_1s_samples", |b| {
        b.iter(|| oe.identify(&p, black_box(&noisy), &solver).unwrap())
    });
    let ee = EquationError::default();
    c.bench_function("equation_error_250s_1s_samples", |b| {
        b.iter(|| ee.identify(&p, black_box(&noisy), &solver).unwrap())
    });
    let mut g = c.benchmark_group("monte_carlo");
    g.sample_size(10);
    let mc = MonteCarlo::new(100, 0, NoiseModel::default()).unwrap();
    let method = Method::OutputError(oe.clone());
    let truth = QuadraticHydro::report().six();
    g.bench_function("output_error_100_runs", |b| {
        b.iter(|| mc.run(&p, black_box(&clean), &truth, &method, &solver).unwrap())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
