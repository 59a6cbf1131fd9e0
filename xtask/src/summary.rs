//! The identification results of one method on one input, summarised over the runs.

/// The identification results of one method on one input, over the runs.
#[derive(Debug, Clone)]
pub struct MethodSummary {
    /// Mean estimate per coefficient.
    pub mean: Vec<f64>,
    /// Mean reported (conventional) standard error.
    pub mean_std_error: Vec<f64>,
    /// Mean colored-residual corrected standard error.
    pub mean_std_error_corrected: Vec<f64>,
    /// Sample standard deviation of the estimates.
    pub sd: Vec<f64>,
    /// |mean - true|.
    pub error: Vec<f64>,
    /// Mean of `error` over the coefficients (the report's "avg. error").
    pub avg_error: f64,
}

impl MethodSummary {
    /// Summarises per-run estimates and standard errors against the truth.
    pub fn new(estimates: &[Vec<f64>], std_errors: &[Vec<f64>], corrected: &[Vec<f64>], truth: &[f64]) -> Self {
        let n = estimates.len() as f64;
        let p = truth.len();
        let mean_of = |v: &[Vec<f64>], i: usize| v.iter().map(|r| r[i]).sum::<f64>() / n;
        let mean: Vec<f64> = (0..p).map(|i| mean_of(estimates, i)).collect();
        let sd = (0..p)
            .map(|i| (estimates.iter().map(|r| (r[i] - mean[i]).powi(2)).sum::<f64>() / (n - 1.0)).sqrt())
            .collect();
        let error: Vec<f64> = (0..p).map(|i| (mean[i] - truth[i]).abs()).collect();
        Self {
            avg_error: error.iter().sum::<f64>() / p as f64,
            mean_std_error: (0..p).map(|i| mean_of(std_errors, i)).collect(),
            mean_std_error_corrected: (0..p).map(|i| mean_of(corrected, i)).collect(),
            mean,
            sd,
            error,
        }
    }

    /// The summary as JSON.
    pub fn json(&self) -> serde_json::Value {
        serde_json::json!({
            "estimate": self.mean, "std_error": self.mean_std_error,
            "std_error_corrected": self.mean_std_error_corrected, "sd": self.sd,
            "error": self.error, "avg_error": self.avg_error,
        })
    }
}
