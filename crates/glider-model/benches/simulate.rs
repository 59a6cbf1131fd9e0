//! Simulation of the report's 250-s experiment with the adaptive integrator at 1e-8.
use ballast_actuator::{FillTrajectory, Schedule, Stage, TwinEngines};
use criterion::{Criterion, criterion_group, criterion_main};
use glider_model::integrate::{Dopri5, Integrator, Rk4};
use glider_model::simulate::{output_grid, run};
use glider_model::steady::{steady_glide, twin_fills};
use glider_model::{GlideSpec, QuadraticHydro, TwinEngineGlider, Vehicle};
use std::hint::black_box;

fn setup() -> (TwinEngineGlider<f64, QuadraticHydro>, FillTrajectory, nalgebra::SVector<f64, 6>) {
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
    let fills = FillTrajectory::new(&sched, f0, 250.0).unwrap();
    (TwinEngineGlider { vehicle: v, engines, hydro: h }, fills, s.twin_state())
}

fn bench(c: &mut Criterion) {
    let (g, fills, y0) = setup();
    let bp = fills.breakpoints();
    let dopri = Dopri5::new(1e-8, 1e-8).unwrap();
    let sys = g.system(&fills);
    let (_, stats) = dopri.integrate(&sys, 0.0, &y0, 250.0, &bp, &[], |_, _, _| {}).unwrap();
    eprintln!("dopri5 1e-8: {stats:?}");
    c.bench_function("simulate_250s_dopri5_1e-8_final_state", |b| {
        b.iter(|| dopri.integrate(&sys, 0.0, black_box(&y0), 250.0, &bp, &[], |_, _, _| {}).unwrap())
    });
    let grid = output_grid(250.0, 0.1).unwrap();
    c.bench_function("simulate_250s_dopri5_1e-8_2501_outputs", |b| {
        b.iter(|| run(&g, &fills, black_box(&y0), &grid, &dopri).unwrap())
    });
    let rk4 = Rk4::new(0.1).unwrap();
    c.bench_function("simulate_250s_rk4_dt0.1", |b| {
        b.iter(|| rk4.integrate(&sys, 0.0, black_box(&y0), 250.0, &bp, &[], |_, _, _| {}).unwrap())
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
