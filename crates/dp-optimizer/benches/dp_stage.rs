//! One stage of the search: every legal decision of the report's grid evaluated from the
//! initial checkpoint (what each beam member costs per stage), at the search tolerance.
use ballast_actuator::Stage;
use criterion::{Criterion, criterion_group, criterion_main};
use dp_optimizer::{DesignConfig, legal_decisions};
use glider_model::VehicleFile;
use glider_model::integrate::Dop853;
use glider_model::steady::{steady_glide, twin_fills};
use glider_model::{GlideSpec, QuadraticHydro, Vehicle};
use rayon::prelude::*;
use sensitivity::Experiment;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let file = VehicleFile::report();
    let cfg = DesignConfig::default();
    let engines = file.require_engines().unwrap();
    let (v, h) = (Vehicle::report(), QuadraticHydro::report());
    let s = steady_glide(&v, &h, (-30f64).to_radians(), GlideSpec::Speed(0.4)).unwrap();
    let trim = twin_fills(&v, &engines, &s).unwrap();
    let exp = Experiment::from_file(&file)
        .unwrap()
        .with_monitor_interval(Some(cfg.constraints.monitor_interval_s))
        .unwrap()
        .with_integrator(Dop853::new(cfg.search.search_rtol, cfg.search.search_rtol * 0.1).unwrap());
    let legal = legal_decisions(&cfg.grid, trim, engines.capacity);
    let cp = exp.start(&s.twin_state(), trim).unwrap();
    eprintln!("{} legal decisions per stage", legal.len());
    c.bench_function("dp_stage_all_decisions_parallel", |b| {
        b.iter(|| {
            legal
                .par_iter()
                .map(|d| {
                    let (f, a) = d.commands(trim);
                    let st = Stage { t_start: 0.0, fore_cmd: f, aft_cmd: a, max_rate: d.rate };
                    exp.advance(black_box(&cp), &[st], d.duration).unwrap().samples
                })
                .sum::<usize>()
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
