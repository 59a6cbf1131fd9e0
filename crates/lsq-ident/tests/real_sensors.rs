//! Identification from what a glider logs: pitch, depth and speed (no body velocities), samples
//! from t = 1 s with no t = 0 row, a starting guess far from the truth (k_l 110, k_d0 2.6,
//! k_d 35, k_m -80) and the depth offset unknown. Seeded Monte Carlo over the report's 250-s
//! experiment (`examples/pulses.csv`), 1-s samples, noise sigma = (2e-3 rad, 0.02 m, 0.01 m/s).
//!
//! * `trim` (the start is the steady glide of the known fills for the current coefficients)
//!   and `estimate` (Omega2, v1, v3, theta at t = 0 estimated) must be unbiased within 4
//!   Monte Carlo standard errors of the mean, and both the sample standard deviation and the
//!   mean reported standard error must be within 0.9-1.1 of the Cramer-Rao bound of the
//!   sensitivity crate, for every coefficient.
//! * The old fixed start (the steady glide of `--glide-angle-deg/--speed` computed once with
//!   the guessed coefficients, held fixed: `known`) is the regression test of why `trim`
//!   exists: its estimates are biased by many standard errors.
//!
//! Runs: 1000 per mode (seeds 30000, 30001, ...). The relative standard deviation of a sample
//! standard deviation of n normal draws is 1 / sqrt(2 (n - 1)), 2.2 % for n = 1000, so 0.9-1.1
//! is 4.5 of those for each coefficient (with 200 runs it would be 2.0: one coefficient in four
//! would fail by chance; the first 300 runs alone gave sd/CRB 0.88 for k_l0 in both modes).
//! Cost: about 70 s of CPU in the dev profile (docs/performance.md), on two cores by rayon.
mod common;
use common::*;
use glider_model::integrate::Dop853;
use glider_model::steady::steady_glide;
use glider_model::{GlideSpec, OutputSet, QuadraticHydro};
use lsq_ident::{FaerSvd, IdentProblem, Identification, InitialState, NoiseWeighting, ObservedData, OutputError};
use rayon::prelude::*;
use sensitivity::{Experiment, Sensors};

const RUNS: usize = 1000;
const SEED: u64 = 30_000;
const SIGMA: [f64; 3] = [2e-3, 0.02, 0.01];
const DEPTH0: f64 = 12.5;

fn outputs() -> OutputSet {
    "theta,depth,speed".parse().unwrap()
}

fn guess() -> QuadraticHydro {
    QuadraticHydro { k_l: 110.0, k_d0: 2.6, k_d: 35.0, k_m: -80.0, ..QuadraticHydro::report() }
}

/// Noise-free pitch, depth and speed of the true model from the true steady glide at depth
/// `DEPTH0` (simulated at rtol 1e-13).
fn clean() -> ObservedData {
    let mut p = problem();
    p.y0[1] = DEPTH0;
    let t = times(1.0);
    let exp = Experiment::new(p.vehicle, QuadraticHydro::report(), p.engines)
        .with_sensors(Sensors::new(outputs(), &SIGMA).unwrap())
        .unwrap()
        .with_integrator(Dop853::new(1e-13, 1e-15).unwrap());
    let hist = exp.history(&p.schedule, &p.y0, p.fills0, p.t_end, &t).unwrap();
    ObservedData::new(outputs(), t, hist.into_iter().map(|h| h.outputs).collect()).unwrap()
}

/// The problem as a user without a t = 0 row sets it up: the guessed coefficients, the known
/// fills, and the steady glide of -30 deg, 0.4 m/s computed with the guess at depth 0.
fn guessed_problem() -> IdentProblem {
    let p = problem();
    let g = steady_glide(&p.vehicle, &guess(), (-30f64).to_radians(), GlideSpec::Speed(0.4)).unwrap();
    IdentProblem { hydro: guess(), y0: g.twin_state(), ..p }
}

/// How the start is defined: its mode and, for a trim start known by its glide angle and
/// speed (the true -30 deg, 0.4 m/s) instead of its fills, that glide.
#[derive(Debug, Clone, Copy)]
struct Start(InitialState, Option<(f64, f64)>);

const FILLS_KNOWN_TRIM: Start = Start(InitialState::Trim, None);

fn glide_known_trim() -> Start {
    Start(InitialState::Trim, Some(((-30f64).to_radians(), 0.4)))
}

fn method(start: Start) -> OutputError {
    OutputError { initial: start.0, trim_glide: start.1, noise: NoiseWeighting::Estimated, ..OutputError::default() }
}

fn monte_carlo(start: Start, runs: usize) -> Vec<Identification> {
    let (mut p, clean) = (guessed_problem(), clean());
    if start.1.is_some() {
        // Known by the glide: the fills given are a placeholder (half full), replaced at
        // every iterate by the fills of that glide for the current coefficients.
        p.fills0 = (0.5, 0.5);
    }
    let oe = method(start);
    (0..runs)
        .into_par_iter()
        .map(|i| {
            let z = lsq_ident::standard_normals(SEED + i as u64, 3 * clean.len());
            let y = clean.y.iter().enumerate().map(|(k, y)| (0..3).map(|j| y[j] + SIGMA[j] * z[3 * k + j]).collect());
            let data = clean.with_outputs(y.collect());
            oe.identify_observed(&[(p.clone(), data)], &FaerSvd::new()).unwrap()
        })
        .collect()
}

/// The Cramer-Rao bounds at the truth for the same sensors and start.
fn crb(start: Start) -> Vec<f64> {
    let mut p = problem();
    p.y0[1] = DEPTH0;
    Experiment::new(p.vehicle, QuadraticHydro::report(), p.engines)
        .with_sensors(Sensors::new(outputs(), &SIGMA).unwrap())
        .unwrap()
        .with_initial_state(start.0)
        .unwrap()
        .with_trim_glide(start.1)
        .unwrap()
        .with_integrator(Dop853::new(1e-10, 1e-12).unwrap())
        .information(&p.schedule, &p.y0, p.fills0, p.t_end)
        .unwrap()
        .crb_sd()
        .unwrap()
}

struct Stats {
    name: String,
    bias: f64,
    sem: f64,
    sd: f64,
    mean_se: f64,
}

fn stats(r: &[Identification], truth: &[f64]) -> Vec<Stats> {
    let n = r.len() as f64;
    (0..truth.len())
        .map(|j| {
            let mean = r.iter().map(|x| x.estimate[j]).sum::<f64>() / n;
            let sd = (r.iter().map(|x| (x.estimate[j] - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
            let mean_se = r.iter().map(|x| x.std_error[j]).sum::<f64>() / n;
            Stats { name: r[0].names[j].clone(), bias: mean - truth[j], sem: sd / n.sqrt(), sd, mean_se }
        })
        .collect()
}

fn check_efficient(start: Start) {
    let initial = start;
    let r = monte_carlo(start, RUNS);
    assert!(r.iter().all(|x| x.converged), "{initial:?}: every identification converges");
    let iterations = r.iter().map(|x| x.iterations).sum::<usize>() as f64 / r.len() as f64;
    eprintln!("{initial:?}: {} runs, {iterations:.1} iterations on average", r.len());
    let crb = crb(start);
    let mut truth = truth().to_vec();
    truth.push(DEPTH0);
    let s = stats(&r, &truth);
    for (c, b) in s.iter().zip(&crb) {
        eprintln!(
            "{initial:?} {:<8} bias {:>10.3e} = {:>6.2} sem, sd/CRB {:.3}, mean se/CRB {:.3}",
            c.name,
            c.bias,
            c.bias / c.sem,
            c.sd / b,
            c.mean_se / b
        );
    }
    for (c, b) in s.iter().zip(&crb) {
        assert!(c.bias.abs() < 4.0 * c.sem, "{initial:?} {}: bias {:e} vs sem {:e}", c.name, c.bias, c.sem);
        assert!((0.9..=1.1).contains(&(c.sd / b)), "{initial:?} {}: sd {:e} vs CRB {:e}", c.name, c.sd, b);
        assert!(
            (0.9..=1.1).contains(&(c.mean_se / b)),
            "{initial:?} {}: mean se {:e} vs CRB {:e}",
            c.name,
            c.mean_se,
            b
        );
    }
}

#[test]
fn trim_start_is_unbiased_and_efficient() {
    check_efficient(FILLS_KNOWN_TRIM);
}

/// The start known only by its glide angle and speed (what a logger without fill columns
/// gives): the fills follow the coefficients too.
#[test]
fn trim_start_known_by_its_glide_is_unbiased_and_efficient() {
    check_efficient(glide_known_trim());
}

#[test]
fn estimated_start_is_unbiased_and_efficient() {
    check_efficient(Start(InitialState::Estimate, None));
}

/// Why `trim` exists: the fixed start computed from the guessed coefficients puts every
/// iterate's trajectory in the wrong place, and the estimates land far from the truth (at
/// least one coefficient more than 10 of its Monte Carlo standard errors of the mean and more
/// than 3 Cramer-Rao standard deviations off: an unbiased estimator gives either with
/// probability below 1e-20).
#[test]
fn fixed_start_from_the_guess_is_biased() {
    let r = monte_carlo(Start(InitialState::Known, None), 100);
    let crb = crb(Start(InitialState::Known, None));
    let mut truth = truth().to_vec();
    truth.push(DEPTH0);
    let s = stats(&r, &truth);
    for (c, b) in s.iter().zip(&crb) {
        eprintln!("Known {:<8} bias {:>10.3e} = {:>8.1} sem = {:>6.1} CRB", c.name, c.bias, c.bias / c.sem, c.bias / b);
    }
    let biased = s.iter().zip(&crb).filter(|(c, b)| c.bias.abs() > 10.0 * c.sem && c.bias.abs() > 3.0 * **b);
    assert!(biased.count() >= 1, "the fixed start shows no bias");
}
