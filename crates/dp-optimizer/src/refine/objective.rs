//! What the refinement of the physical problem minimises.
use crate::DesignError;
use crate::problem::DesignProblem;
use ballast_actuator::Schedule;
use rayon::prelude::*;

/// What the refinement minimises.
pub(crate) enum Objective<'a> {
    /// The criterion at the nominal coefficients.
    Nominal,
    /// The mean of the criterion over coefficient samples (each a problem of its own vehicle).
    Mean(&'a [DesignProblem]),
}

impl Objective<'_> {
    /// The objective of a schedule whose nominal cost is `nominal` (the samples in parallel,
    /// summed in their order).
    pub(crate) fn cost(&self, nominal: f64, schedule: &Schedule, duration: f64) -> Result<f64, DesignError> {
        Ok(match self {
            Objective::Nominal => nominal,
            Objective::Mean(samples) => {
                let costs: Vec<Result<f64, DesignError>> =
                    samples.par_iter().map(|s| s.evaluate(schedule, duration).map(|e| e.cost)).collect();
                let mut sum = 0.0;
                for c in costs {
                    sum += c?;
                }
                sum / samples.len() as f64
            }
        })
    }
}
