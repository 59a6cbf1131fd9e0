//! Simulation of the report's 250-s experiment with the adaptive integrators (Dopri5 and
//! Dop853) at 1e-8, a Dopri5-Dop853 comparison at (rtol, atol) = (1e-8, 1e-9) and (1e-9, 1e-9),
//! and RK4.
use ballast_actuator::FillTrajectory;
use criterion::{Criterion, criterion_group, criterion_main};
use glider_model::integrate::{Dop853, Dopri5, Integrator, Rk4};
use glider_model::simulate::{Sample, output_grid, run};
use glider_model::{QuadraticHydro, TwinEngineGlider};
use std::hint::black_box;

fn setup() -> (TwinEngineGlider<f64, QuadraticHydro>, FillTrajectory, nalgebra::SVector<f64, 6>) {
    let e = glider_model::example::four_stage();
    (e.glider, e.fills, e.y0)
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
    let dop853 = Dop853::new(1e-8, 1e-8).unwrap();
    let (_, stats) = dop853.integrate(&sys, 0.0, &y0, 250.0, &bp, &[], |_, _, _| {}).unwrap();
    eprintln!("dop853 1e-8: {stats:?}");
    c.bench_function("simulate_250s_dop853_1e-8_final_state", |b| {
        b.iter(|| dop853.integrate(&sys, 0.0, black_box(&y0), 250.0, &bp, &[], |_, _, _| {}).unwrap())
    });
    c.bench_function("simulate_250s_dop853_1e-8_2501_outputs", |b| {
        b.iter(|| run(&g, &fills, black_box(&y0), &grid, &dop853).unwrap())
    });

    // Both adaptive methods at two tolerance pairs: work, and accuracy on outputs at every
    // second against a Dop853 reference at 1e-13.
    let seconds = output_grid(250.0, 1.0).unwrap();
    let (reference, _) = run(&g, &fills, &y0, &seconds, &Dop853::new(1e-13, 1e-13).unwrap()).unwrap();
    let (check, _) = run(&g, &fills, &y0, &seconds, &Dopri5::new(1e-13, 1e-14).unwrap()).unwrap();
    eprintln!("reference check, Dopri5 at (1e-13, 1e-14): {}", describe(&errors(&check, &reference)));
    for (rtol, atol) in [(1e-8, 1e-9), (1e-9, 1e-9)] {
        let d5 = Dopri5::new(rtol, atol).unwrap();
        let d8 = Dop853::new(rtol, atol).unwrap();
        compare(c, "dopri5", &d5, (rtol, atol), &g, &fills, &y0, &bp, &seconds, &reference);
        compare(c, "dop853", &d8, (rtol, atol), &g, &fills, &y0, &bp, &seconds, &reference);
    }

    let rk4 = Rk4::new(0.1).unwrap();
    c.bench_function("simulate_250s_rk4_dt0.1", |b| {
        b.iter(|| rk4.integrate(&sys, 0.0, black_box(&y0), 250.0, &bp, &[], |_, _, _| {}).unwrap())
    });
}

/// The states compared: theta, Omega2, v1, v3.
const COMPARED: [(usize, &str); 4] = [(2, "theta"), (3, "omega2"), (4, "v1"), (5, "v3")];

/// Worst error of each compared state against `reference`, relative to the state's max |value|
/// over the reference run.
fn errors(run: &[Sample], reference: &[Sample]) -> [f64; 4] {
    assert_eq!(run.len(), reference.len());
    COMPARED.map(|(i, _)| {
        let scale = reference.iter().map(|s| s.state[i].abs()).fold(0.0, f64::max);
        let worst = run.iter().zip(reference).map(|(a, r)| (a.state[i] - r.state[i]).abs()).fold(0.0, f64::max);
        worst / scale
    })
}

/// The errors per state and the worst of them, for printing.
fn describe(e: &[f64; 4]) -> String {
    let parts: Vec<String> = COMPARED.iter().zip(e).map(|((_, name), v)| format!("{name} {v:.2e}")).collect();
    format!("worst {:.2e} ({})", e.iter().copied().fold(0.0, f64::max), parts.join(", "))
}

/// Prints the work and accuracy of `integ` at `tol` and benchmarks the 250-s run to the final
/// state and with the outputs at every second.
fn compare<I: Integrator>(
    c: &mut Criterion,
    name: &str,
    integ: &I,
    tol: (f64, f64),
    g: &TwinEngineGlider<f64, QuadraticHydro>,
    fills: &FillTrajectory,
    y0: &nalgebra::SVector<f64, 6>,
    bp: &[f64],
    seconds: &[f64],
    reference: &[Sample],
) {
    let sys = g.system(fills);
    let (_, stats) = integ.integrate(&sys, 0.0, y0, 250.0, bp, &[], |_, _, _| {}).unwrap();
    let (samples, out_stats) = run(g, fills, y0, seconds, integ).unwrap();
    eprintln!(
        "{name} rtol {:e} atol {:e}: {stats:?}; with 251 outputs {} rhs evals; {}",
        tol.0,
        tol.1,
        out_stats.rhs_evals,
        describe(&errors(&samples, reference))
    );
    let id = format!("simulate_250s_{name}_{:e}_{:e}", tol.0, tol.1);
    c.bench_function(&format!("{id}_final_state"), |b| {
        b.iter(|| integ.integrate(&sys, 0.0, black_box(y0), 250.0, bp, &[], |_, _, _| {}).unwrap())
    });
    c.bench_function(&format!("{id}_251_outputs"), |b| {
        b.iter(|| run(g, fills, black_box(y0), seconds, integ).unwrap())
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
