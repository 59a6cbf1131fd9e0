//! What every refinement solver works on: a problem whose variables are laid out in blocks
//! ([`Layout`]) and whose feasible points are evaluated ([`RefineProblem`]), and those points.
use crate::DesignError;
use crate::layout::Layout;
use crate::result::DesignResult;

/// A feasible point of a refinement.
#[derive(Clone)]
pub(crate) struct Point {
    /// The variables.
    pub x: Vec<f64>,
    /// The objective (nominal cost, or the mean over the samples).
    pub cost: f64,
    /// The design at `x`, evaluated at the nominal coefficients.
    pub result: DesignResult,
}

/// What a refined design carries over from its start: the search's cost and evaluation count.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Origin {
    /// Cost of the design the search found.
    pub search_cost: f64,
    /// Partial designs the search evaluated.
    pub evaluations: usize,
}

impl Origin {
    /// The origin of a design.
    pub(crate) fn of(d: &DesignResult) -> Self {
        Self { search_cost: d.search_cost, evaluations: d.evaluations }
    }
}

/// A refinement problem: bounded variables and the evaluation of a point at the final tolerance.
pub(crate) trait RefineProblem: Sync {
    /// The variables and their bounds.
    fn layout(&self) -> &Layout;

    /// The point at `x`, or `None` when a constraint fails; the design carries `origin`.
    fn eval(&self, x: &[f64], origin: Origin) -> Result<Option<Point>, DesignError>;
}
