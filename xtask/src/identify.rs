//! The noisy experiments of the study and their identification by both methods.
//!
//! Each experiment simulates the true glider under the input at a tight tolerance
//! (rtol 1e-12), samples (Omega2, v1, v3) every second, adds white Gaussian noise from its own
//! seed (base seed + run index: the same numbers on every machine and thread count), and
//! identifies the six K's by equation error (the report's method) and by output error started
//! from the equation-error estimate.
use crate::input::InputRun;
use crate::summary::MethodSummary;
use anyhow::Result;
use glider_model::VehicleFile;
use lsq_ident::{EquationError, IdentProblem, Measurements, NalgebraSvd, OutputError, add_noise};
use rayon::prelude::*;
use sensitivity::NoiseModel;

/// Equation-error and output-error summaries of `runs` noisy experiments with `input`.
pub fn summaries(
    file: &VehicleFile,
    input: &InputRun,
    trim: (f64, f64),
    y0: &nalgebra::SVector<f64, 6>,
    runs: usize,
    base_seed: u64,
    tick: &mut dyn FnMut(usize),
) -> Result<(MethodSummary, MethodSummary)> {
    let engines = file.require_engines()?;
    let problem = IdentProblem::new(
        file.vehicle,
        file.hydrodynamics,
        engines,
        input.schedule.clone(),
        *y0,
        trim,
        input.duration,
    )?;
    let times: Vec<f64> = (1..=(input.duration.floor() as usize)).map(|k| k as f64).collect();
    let (clean, _) = problem.simulate(&file.hydrodynamics, &times, 1e-12, 1e-14)?;
    let noise = NoiseModel::default();
    let solver = NalgebraSvd::new();
    let mut results = Vec::with_capacity(runs);
    // Chunks keep the progress bar moving; within a chunk the runs are parallel and ordered.
    for chunk in (0..runs).collect::<Vec<_>>().chunks(4) {
        let part: Vec<Result<_>> = chunk
            .par_iter()
            .map(|&k| {
                let data = Measurements::new(times.clone(), add_noise(&clean, &noise, base_seed + k as u64))?;
                let ee = EquationError::default().identify(&problem, &data, &solver)?;
                let start = problem.with_hydro(ee.hydro(&file.hydrodynamics));
                let oe = OutputError::default().identify(&start, &data, &solver)?;
                Ok((ee, oe))
            })
            .collect();
        for r in part {
            results.push(r?);
        }
        tick(chunk.len());
    }
    let truth = file.hydrodynamics.six().to_vec();
    let pick = |f: &dyn Fn(&(lsq_ident::Identification, lsq_ident::Identification)) -> &lsq_ident::Identification,
                g: &dyn Fn(&lsq_ident::Identification) -> Vec<f64>| {
        results.iter().map(|r| g(f(r))).collect::<Vec<_>>()
    };
    let summary =
        |f: &dyn Fn(&(lsq_ident::Identification, lsq_ident::Identification)) -> &lsq_ident::Identification| {
            MethodSummary::new(
                &pick(f, &|i| i.estimate.clone()),
                &pick(f, &|i| i.std_error.clone()),
                &pick(f, &|i| i.std_error_corrected.clone()),
                &truth,
            )
        };
    Ok((summary(&|r| &r.0), summary(&|r| &r.1)))
}
