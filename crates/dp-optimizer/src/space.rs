//! The search space (`search.space`).
use serde::{Deserialize, Serialize};
use std::fmt;

/// The search space (`search.space`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Space {
    /// The physical problem of `[bounds]` (`physical`).
    #[default]
    Physical,
    /// The report's grid of `[grid]` (`report-grid`: one amplitude for both engines, commands
    /// beyond `0..capacity` illegal, refinement at the search's total duration).
    ReportGrid,
}

impl Space {
    /// The name the configuration spells it with.
    pub fn name(self) -> &'static str {
        match self {
            Self::Physical => "physical",
            Self::ReportGrid => "report-grid",
        }
    }
}

impl fmt::Display for Space {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}
