//! One Fisher matrix of a 250-s schedule (the four-stage example), six coefficients, 1-s
//! samples.
use criterion::{Criterion, criterion_group, criterion_main};
use sensitivity::{AOptimal, DesignCriterion, Experiment, SensitivityMethod};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let e = glider_model::example::four_stage();
    let g = e.glider;
    let (sched, y0, f0) = (e.schedule, e.y0, e.fills0);
    let exp = Experiment::new(g.vehicle, g.hydro, g.engines);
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
