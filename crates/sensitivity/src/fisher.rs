//! The Fisher information of a sampled experiment and its Cramer-Rao bounds.
use crate::SensitivityError;
use crate::identifiable::{SINGULAR_RATIO, check_identifiable};
use nalgebra::DMatrix;

/// The Fisher information `F = sum_k S_k^T R^-1 S_k` of an experiment.
#[derive(Debug, Clone, PartialEq)]
pub struct FisherInfo {
    /// Parameter names, in the order of the rows.
    pub names: Vec<String>,
    /// Nominal parameter values (the scales of the A-optimal criterion).
    pub nominal: Vec<f64>,
    /// The information matrix (symmetric, positive semi-definite).
    pub matrix: DMatrix<f64>,
    /// Number of samples.
    pub samples: usize,
}

impl FisherInfo {
    /// Wraps an information matrix.
    pub fn new(names: Vec<String>, nominal: Vec<f64>, matrix: DMatrix<f64>, samples: usize) -> Self {
        Self { names, nominal, matrix, samples }
    }

    /// The Cramer-Rao bound: the inverse of F, or an error naming the unidentifiable
    /// parameters.
    pub fn covariance(&self) -> Result<DMatrix<f64>, SensitivityError> {
        check_identifiable(&self.matrix, &self.names)?;
        // Invert the normalised matrix D^-1 F D^-1 (D = sqrt(diag F)) for accuracy.
        let d: Vec<f64> = (0..self.matrix.nrows()).map(|i| self.matrix[(i, i)].sqrt()).collect();
        let n = DMatrix::from_fn(d.len(), d.len(), |i, j| self.matrix[(i, j)] / (d[i] * d[j]));
        let inv = n.cholesky().map(|c| c.inverse()).ok_or_else(|| SensitivityError::Singular {
            ratio: 0.0,
            threshold: SINGULAR_RATIO,
            involved: self.names.clone(),
        })?;
        Ok(DMatrix::from_fn(d.len(), d.len(), |i, j| inv[(i, j)] / (d[i] * d[j])))
    }

    /// Cramer-Rao lower bounds of the standard deviations, sqrt(diag F^-1).
    pub fn crb_sd(&self) -> Result<Vec<f64>, SensitivityError> {
        let c = self.covariance()?;
        Ok((0..c.nrows()).map(|i| c[(i, i)].sqrt()).collect())
    }
}
