//! Stage-wise evaluation of an experiment: the information is additive over the samples,
//! `F(t_end) = F(cp.t) + sum_{cp.t < t_k <= t_end} S_k^T R^-1 S_k`, so a checkpoint after a prefix
//! of the schedule is advanced along the next stages' fills without re-simulating the prefix;
//! a whole schedule is one advance from the start, and the output histories are observed on
//! the way.
use crate::{Checkpoint, Experiment, FisherInfo, SensitivityError, SensitivitySample, propagate};
use ballast_actuator::{FillTrajectory, Schedule, Stage};
use glider_model::integrate::Integrator;
use nalgebra::SVector;

impl<I: Integrator> Experiment<I> {
    /// Evaluates `stages` (the first starting at `cp.t`) until `t_end` from the checkpoint,
    /// adding the information of the samples in `(cp.t, t_end]`.
    pub fn advance(&self, cp: &Checkpoint, stages: &[Stage], t_end: f64) -> Result<Checkpoint, SensitivityError> {
        let fills = FillTrajectory::from_stages(cp.t, cp.fills, stages, self.engines.capacity, t_end)?;
        let (next, _) = propagate::advance(self, cp, &fills, None)?;
        Ok(next)
    }

    /// The information of a whole schedule from the steady state `y0` with fills `fills0`; an
    /// error ([`SensitivityError::NoSamples`]) when `t_end` is shorter than the sample interval.
    pub fn information(
        &self,
        schedule: &Schedule,
        y0: &SVector<f64, 6>,
        fills0: (f64, f64),
        t_end: f64,
    ) -> Result<FisherInfo, SensitivityError> {
        self.check_samples(t_end)?;
        let cp = self.advance(&self.start(y0, fills0)?, schedule.stages(), t_end)?;
        Ok(FisherInfo::new(self.names(), self.nominal(), cp.info, cp.samples))
    }

    /// The time histories of the outputs and their sensitivities at `times` (sorted, in
    /// `[0, t_end]`), e.g. for plots or finite-difference checks.
    pub fn history(
        &self,
        schedule: &Schedule,
        y0: &SVector<f64, 6>,
        fills0: (f64, f64),
        t_end: f64,
        times: &[f64],
    ) -> Result<Vec<SensitivitySample>, SensitivityError> {
        let cp = self.start(y0, fills0)?;
        let fills = FillTrajectory::new(schedule, cp.fills, t_end)?;
        let (_, hist) = propagate::advance(self, &cp, &fills, Some(times))?;
        Ok(hist)
    }
}
