//! The statistical acceptance test of the output-error estimator: 200 seeded noisy experiments
//! with the fixed schedule of `examples/pulses.csv`. The estimates must be unbiased within their
//! Monte Carlo standard error, efficient (their spread that of the linearised estimator, whose
//! covariance is the Cramer-Rao bound) and their reported standard errors the Cramer-Rao bounds
//! of the sensitivity crate.
//!
//! Bounds from the number of runs n = 200 (not tuned):
//! * bias: |mean - K| < 3.8 sem. Six coefficients at a family-wise level of 1e-3 (Bonferroni)
//!   need the two-sided normal quantile of 1 - 1e-3 / 12, which is 3.76.
//! * spread: a sample standard deviation of 200 runs is itself uncertain by
//!   1 / sqrt(2 (n - 1)) = 5 %, too loose to see an inefficient estimator against the bound
//!   (8 % below it for K_M in these runs). So each run is paired with the linearised estimator
//!   on the same noise, `delta_i = F^-1 sum_k S_k^T R^-1 n_ik` (S from the sensitivity crate's
//!   history, F and R^-1 written out here), whose covariance is exactly F^-1: the estimates'
//!   deviations must follow it run by run. Their difference is the estimator's second-order
//!   remainder, O(CRB) relative to the CRB itself; the bound on its standard deviation is 15 %
//!   of the CRB (observed 4 to 6 %), and the ratio of the two spreads must be 1 within 5 %
//!   (observed below 0.7 %). A wrong weight or a wrong Jacobian moves the estimate off the efficient
//!   linear one by tens of percent of the CRB.
//! * reported standard errors: the mean of the 200 reported errors against the CRB, within
//!   4 Monte Carlo standard errors of that mean (`sd(se_i) / sqrt(n)`, about 0.3 %) plus 2 %
//!   for the linearisation at the estimate instead of the truth and the estimated noise
//!   variance (observed 0.6 %). A v3 weight of 1 instead of 1 / sigma^2 in the bound's
//!   information moves it by 38 %.
//!
//! Equation error on the same noise is checked against its predicted errors-in-variables bias
//! in `equation_error_bias.rs`.
mod common;
use common::*;
use glider_model::QuadraticHydro;
use lsq_ident::{FaerSvd, Method, MonteCarlo, MonteCarloReport, OutputError, add_noise};
use nalgebra::{DMatrix, DVector};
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

fn experiment() -> Experiment {
    let p = problem();
    Experiment::new(p.vehicle, QuadraticHydro::report(), p.engines)
        .with_integrator(glider_model::integrate::Dop853::new(1e-10, 1e-12).unwrap())
}

fn crb() -> Vec<f64> {
    let p = problem();
    experiment().information(&p.schedule, &p.y0, p.fills0, p.t_end).unwrap().crb_sd().unwrap()
}

#[test]
fn output_error_is_efficient_and_unbiased_over_200_experiments() {
    let p = problem();
    let (clean, _) = clean(&p, &times(1.0));
    let noise = NoiseModel::default();
    let base_seed = 20_000;
    let mc = MonteCarlo::new(RUNS, base_seed, noise).unwrap();
    let oe = Method::OutputError(OutputError::default());
    let r = mc.run(&p, &clean, &truth(), &oe, &FaerSvd::new()).unwrap();
    let crb = crb();
    table("output error", &r, &crb);
    assert_eq!(r.failed, 0, "every identification converges");
    // The linearised estimator on each run's noise.
    let hist = experiment().history(&p.schedule, &p.y0, p.fills0, p.t_end, &clean.t).unwrap();
    let w = noise.sigma().map(|s| 1.0 / (s * s));
    let mut f = DMatrix::<f64>::zeros(6, 6);
    for s in &hist {
        for (row, wr) in w.iter().enumerate() {
            for a in 0..6 {
                for b in 0..6 {
                    f[(a, b)] += s.sens[(row, a)] * wr * s.sens[(row, b)];
                }
            }
        }
    }
    let f_inv = f.clone().try_inverse().unwrap();
    let k = truth();
    let (mut lin, mut rem) = (vec![vec![]; 6], vec![vec![]; 6]);
    for (i, id) in r.results.iter().enumerate() {
        let noisy = add_noise(&clean.y, &noise, base_seed + i as u64);
        let mut g = DVector::<f64>::zeros(6);
        for ((s, y), y0) in hist.iter().zip(&noisy).zip(&clean.y) {
            for (row, wr) in w.iter().enumerate() {
                for a in 0..6 {
                    g[a] += s.sens[(row, a)] * wr * (y[row] - y0[row]);
                }
            }
        }
        let delta = &f_inv * g;
        for j in 0..6 {
            lin[j].push(delta[j]);
            rem[j].push(id.estimate[j] - k[j] - delta[j]);
        }
    }
    let sd = |x: &[f64]| {
        let m = x.iter().sum::<f64>() / x.len() as f64;
        (x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (x.len() - 1) as f64).sqrt()
    };
    for (j, (c, b)) in r.coefficients.iter().zip(&crb).enumerate() {
        assert!(c.bias.abs() < 3.8 * c.sem, "{}: bias {:e} vs sem {:e}", c.name, c.bias, c.sem);
        let (sd_lin, sd_rem) = (sd(&lin[j]), sd(&rem[j]));
        eprintln!("  {:<6} sd/sd_linear {:.4}, remainder sd/CRB {:.4}", c.name, c.sd / sd_lin, sd_rem / b);
        assert!(sd_rem < 0.15 * b, "{}: estimates off the linearised estimator by sd {sd_rem:e}, CRB {b:e}", c.name);
        assert!((c.sd / sd_lin - 1.0).abs() < 0.05, "{}: sd {:e} vs linearised {sd_lin:e}", c.name, c.sd);
        let se: Vec<f64> = r.results.iter().map(|id| id.std_error[j]).collect();
        let se_sem = sd(&se) / (se.len() as f64).sqrt();
        let tol = 4.0 * se_sem / b + 0.02;
        eprintln!("  {:<6} mean se/CRB - 1 = {:+.4} (tolerance {tol:.4})", c.name, c.mean_std_error / b - 1.0);
        assert!((c.mean_std_error / b - 1.0).abs() < tol, "{}: mean se {:e} vs CRB {:e}", c.name, c.mean_std_error, b);
        // White residuals: the colored-residual correction must leave the standard errors
        // near the conventional ones. It is biased low by the fitted residuals' projection,
        // about (L + 1) P / (q N) = 17 * 6 / 750 = 0.136 in variance (L = 16 lags, P = 6
        // coefficients, q = 3 outputs, N = 250 samples), 0.93 in se (observed 0.94-0.96);
        // the band allows twice that bias, down to sqrt(1 - 0.272) = 0.853, and 2 % above.
        let ratio = c.mean_std_error_corrected / c.mean_std_error;
        eprintln!("  {:<6} mean corrected se / mean se = {ratio:.4}", c.name);
        assert!(
            (0.853..1.02).contains(&ratio),
            "{}: corrected se {:e} vs se {:e}",
            c.name,
            c.mean_std_error_corrected,
            c.mean_std_error
        );
    }
    // The residuals' rms is the noise: E[rms^2] = sigma^2 (1 - P / (q N)), 0.996 sigma; one run's
    // rms of 250 samples scatters by 1 / sqrt(2 * 250) = 4.5 %, the mean of 200 by 0.32 %:
    // within 4 of those and 0.5 % for the approximation.
    for (j, s) in noise.sigma().iter().enumerate() {
        let mean = r.results.iter().map(|id| id.residual_rms[j]).sum::<f64>() / RUNS as f64 / s;
        eprintln!("  output {j}: mean rms / sigma = {mean:.4}");
        assert!((mean - 0.996).abs() < 4.0 * 0.045 / (RUNS as f64).sqrt() + 0.005, "output {j}: rms / sigma {mean}");
    }
}
