//! One Fisher matrix of the 250-s four-stage example for what a glider logs: pitch, depth and
//! speed (three outputs), six coefficients and the depth offset, from a known start and from
//! a trim start (the implicit-function derivative of the steady glide as `S(0)`), with its
//! fills known or only its glide (-30 deg, 0.4 m/s: the fills then follow the coefficients).
use criterion::{Criterion, criterion_group, criterion_main};
use sensitivity::{AOptimal, DesignCriterion, Experiment, InitialState, Sensors};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let e = glider_model::example::four_stage();
    let g = e.glider;
    let (sched, y0, f0) = (e.schedule, e.y0, e.fills0);
    let sensors = Sensors::new("theta,depth,speed".parse().unwrap(), &[2e-3, 0.02, 0.01]).unwrap();
    let exp = Experiment::new(g.vehicle, g.hydro, g.engines).with_sensors(sensors).unwrap();
    for mode in [InitialState::Known, InitialState::Trim] {
        let exp = exp.clone().with_initial_state(mode).unwrap();
        c.bench_function(&format!("fisher_250s_theta_depth_speed_{}", mode.name()), |b| {
            b.iter(|| {
                let f = exp.information(&sched, black_box(&y0), f0, 250.0).unwrap();
                AOptimal.cost(&f).unwrap()
            })
        });
    }
    let exp = exp
        .with_initial_state(InitialState::Trim)
        .unwrap()
        .with_trim_glide(Some(((-30f64).to_radians(), 0.4)))
        .unwrap();
    c.bench_function("fisher_250s_theta_depth_speed_trim_of_the_glide", |b| {
        b.iter(|| {
            let f = exp.information(&sched, black_box(&y0), f0, 250.0).unwrap();
            AOptimal.cost(&f).unwrap()
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
