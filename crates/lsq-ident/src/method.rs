//! The choice between the two identification methods.
use crate::{EquationError, IdentError, IdentProblem, Identification, LeastSquares, Measurements, OutputError};

/// Either identification method.
#[derive(Debug, Clone, PartialEq)]
pub enum Method {
    /// Equation error (report eqs. 13-14).
    EquationError(EquationError),
    /// Output error (maximum likelihood).
    OutputError(OutputError),
}

impl Method {
    /// Runs the method.
    pub fn identify<S: LeastSquares>(
        &self,
        problem: &IdentProblem,
        data: &Measurements,
        solver: &S,
    ) -> Result<Identification, IdentError> {
        match self {
            Self::EquationError(m) => m.identify(problem, data, solver),
            Self::OutputError(m) => m.identify(problem, data, solver),
        }
    }
}
