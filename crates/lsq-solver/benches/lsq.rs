//! Both backends on a 750 x 6 problem: the size of an equation-error fit of the six quadratic
//! hydrodynamic coefficients to 750 samples (columns of very different magnitudes, as in the
//! real regressors).
use criterion::{Criterion, criterion_group, criterion_main};
use lsq_solver::{FaerSvd, LeastSquares, NalgebraSvd};
use nalgebra::{DMatrix, DVector};
use std::hint::black_box;

fn problem() -> (DMatrix<f64>, DVector<f64>) {
    let (m, n) = (750, 6);
    let scale = [1.0, 0.3, 0.02, 5.0, 0.1, 1e-3];
    let a = DMatrix::from_fn(m, n, |i, j| {
        let t = i as f64 * 0.1;
        scale[j] * ((j as f64 + 1.0) * 0.37 * t + j as f64).sin() + 0.05 * scale[j] * ((i * (j + 3)) % 17) as f64
    });
    let x = DVector::from_fn(n, |j, _| 1.0 + j as f64);
    let b = &a * x + DVector::from_fn(m, |i, _| 1e-3 * ((i % 7) as f64 - 3.0));
    (a, b)
}

fn bench(c: &mut Criterion) {
    let (a, b) = problem();
    let names = ["k_l0", "k_l", "k_d0", "k_d", "k_m0", "k_m"];
    let mut group = c.benchmark_group("lsq_750x6");
    let solvers: [(&str, Box<dyn LeastSquares>); 2] =
        [("nalgebra_svd", Box::new(NalgebraSvd::new())), ("faer_svd", Box::new(FaerSvd::new()))];
    for (label, solver) in solvers {
        solver.solve(&a, &b, &names).expect("the bench problem is full rank");
        group.bench_function(label, |bench| {
            bench.iter(|| solver.solve(black_box(&a), black_box(&b), &names).expect("full rank"))
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
