//! The statistical acceptance test of issue 5: 200 seeded noisy experiments with the fixed
//! schedule of `examples/pulses.csv`. The output-error estimates must be unbiased within their
//! Monte Carlo standard error, and both their sample standard deviations and the mean reported
//! standard errors must agree with the Cramer-Rao bounds of the sensitivity crate within 15 %.
//!
//! Bounds from the number of runs n = 200 (not tuned):
//! * bias: |mean - K| < 3.8 sem. Six coefficients at a family-wise level of 1e-3 (Bonferroni)
//!   need the two-sided normal quantile of 1 - 1e-3 / 12, which is 3.76.
//! * spread: the relative standard deviation of a sample standard deviation of n normal draws
//!   is 1 / sqrt(2 (n - 1)) = 5.0 %, so the 15 % bound is three of those.
mod common;
use common::*;
use glider_model::QuadraticHydro;
use lsq_ident::{EquationError, FaerSvd, Method, MonteCarlo, MonteCarloReport, OutputError};
use sensitivity::{Experiment, NoiseModel};

const RUNS: usize = 200;

fn table(label: &str, r: &MonteCarloReport, crb: &[f64]) {
    eprintln!("{label}: {} runs, {} failed", r.runs, r.failed);
    eprintln!(
        "  {:<6} {:>12} {:>12} {:>10} {:>10} {:>10} {:>10} {:>10} {:>8}",
        "coef", "truth", "mean", "bias", "sem", "sd", "mean se", "mean se_c", "CRB"
    );
    for (c, b) in r.coefficients.iter().zip(crb) {
        eprintln!(
            "  {:<6} {:>12.5} {:>12.5} {:>10.3e} {:>10.3e} {:>10.3e} {:>10.3e} {:>10.3e} {:>8.3e}",
            c.name, c.truth, c.mean, c.bias, c.sem, c.sd, c.mean_std_error, c.mean_std_error_corrected, b
        );
    }
}

fn crb() -> Vec<f64> {
    let p = problem();
    let exp = Experiment::new(p.vehicle, QuadraticHydro::report(), p.engines)
        .with_integrator(glider_model::integrate::Dop853::new(1e-10, 1e-12).unwrap());
    exp.information(&p.schedule, &p.y0, p.fills0, p.t_end).unwrap().crb_sd().unwrap()
}

#[test]
fn output_error_is_efficient_and_unbiased_over_200_experiments() {
    let p = problem();
    let (clean, _) = clean(&p, &times(1.0));
    let mc = MonteCarlo::new(RUNS, 20_000, NoiseModel::default()).unwrap();
    let oe = Method::OutputError(OutputError::default());
    let r = mc.run(&p, &clean, &truth(), &oe, &FaerSvd::new()).unwrap();
    let crb = crb();
    table("output error", &r, &crb);
    assert_eq!(r.failed, 0, "every identification converges");
    for (c, b) in r.coefficients.iter().zip(&crb) {
        assert!(c.bias.abs() < 3.8 * c.sem, "{}: bias {:e} vs sem {:e}", c.name, c.bias, c.sem);
        assert!((c.sd / b - 1.0).abs() < 0.15, "{}: sd {:e} vs CRB {:e}", c.name, c.sd, b);
        assert!((c.mean_std_error / b - 1.0).abs() < 0.15, "{}: mean se {:e} vs CRB {:e}", c.name, c.mean_std_error, b);
    }

    // Equation error on the same noise: its bias from the noisy derivatives and regressors is
    // reported as it is, and it is real: far outside its own Monte Carlo standard error for
    // at least one coefficient (a 10-sem offset has probability < 1e-20 for an unbiased
    // estimator).
    let ee = Method::EquationError(EquationError::default());
    let r = mc.run(&p, &clean, &truth(), &ee, &FaerSvd::new()).unwrap();
    table("equation error", &r, &crb);
    assert!(r.coefficients.iter().any(|c| c.bias.abs() > 10.0 * c.sem));
}
