//! One Fisher matrix of a 250-s schedule, six coefficients, 1-s samples.
use ballast_actuator::{Schedule, Stage, TwinEngines};
use criterion::{Criterion, criterion_group, criterion_main};
use glider_model::steady::{steady_glide, twin_fills};
use glider_model::{GlideSpec, QuadraticHydro, Vehicle};
use sensitivity::{AOptimal, DesignCriterion, Experiment, SensitivityMethod};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let (v, h) = (Vehicle::report(), QuadraticHydro::report());
    let engines = TwinEngines::new(0.5, -0.5, 1.0).unwrap();
    let s = steady_glide(&v, &h, (-30f64).to_radians(), GlideSpec::Speed(0.4)).unwrap();
    let f0 = twin_fills(&v, &engines, &s).unwrap();
    let stages = vec![
        Stage { t_start: 0.0, fore_cmd: f0.0 - 0.3, aft_cmd: f0.1 + 0.3, max_rate: 0.004 },
        Stage { t_start: 60.0, fore_cmd: f0.0 + 0.2, aft_cmd: f0.1 - 0.2, max_rate: 0.006 },
        Stage { t_start: 110.0, fore_cmd: f0.0 - 0.1, aft_cmd: f0.1 + 0.1, max_rate: 0.003 },
        Stage { t_start: 170.0, fore_cmd: f0.0 + 0.1, aft_cmd: f0.1 + 0.1, max_rate: 0.005 },
    ];
    let sched = Schedule::new(stages, 1.0, "bench").unwrap();
    let exp = Experiment::new(v, h, engines);
    let y0 = s.twin_state();
    c.bench_function("fisher_250s_6params_1s_samples", |b| {
        b.iter(|| {
            let f = exp.information(&sched, black_box(&y0), f0, 250.0).unwrap();
            AOptimal.cost(&f).unwrap()
        })
    });
    // The same by dual numbers (the propagation used for mass and inertia parameters).
    let dual = exp.clone().with_method(SensitivityMethod::DualNumbers);
    c.bench_function("fisher_250s_6params_1s_samples_dual_numbers", |b| {
        b.iter(|| {
            let f = dual.information(&sched, black_box(&y0), f0, 250.0).unwrap();
            AOptimal.cost(&f).unwrap()
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
