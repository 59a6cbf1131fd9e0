//! One input of the study (the optimal or the conventional) and everything computed from it.
use ballast_actuator::Schedule;
use glider_model::simulate::Sample;
use sensitivity::SensitivitySample;

/// One input of the study and everything computed from it.
pub struct InputRun {
    /// The schedule.
    pub schedule: Schedule,
    /// Duration (s).
    pub duration: f64,
    /// A-optimal cost.
    pub cost: f64,
    /// Largest |alpha| (deg).
    pub max_abs_alpha_deg: f64,
    /// Cramer-Rao standard deviations of the six K's.
    pub crb_sd: Vec<f64>,
    /// Trajectory sampled every 0.5 s (for figures).
    pub trajectory: Vec<Sample>,
    /// Output sensitivities every second (for figures).
    pub sensitivities: Vec<SensitivitySample>,
}
