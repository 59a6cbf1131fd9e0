//! The design criterion (`search.criterion`) and the cost function it names.
use crate::{DesignError, Keyword};
use sensitivity::{AOptimal, DOptimal, DesignCriterion, EOptimal};
use serde::{Deserialize, Serialize};
use std::fmt;

/// The design criterion (`search.criterion`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Criterion {
    /// The trace of the scaled inverse information, `s_i = max(|p_i|, 1)` (`a_optimal`).
    #[default]
    AOptimal,
    /// `-ln det F` (`d_optimal`).
    DOptimal,
    /// `1 / lambda_min(F)` (`e_optimal`).
    EOptimal,
}

impl Criterion {
    /// The name the configuration spells it with.
    pub fn name(self) -> &'static str {
        match self {
            Self::AOptimal => "a_optimal",
            Self::DOptimal => "d_optimal",
            Self::EOptimal => "e_optimal",
        }
    }

    /// Its cost function.
    pub fn cost_function(self) -> Box<dyn DesignCriterion> {
        match self {
            Self::AOptimal => Box::new(AOptimal),
            Self::DOptimal => Box::new(DOptimal),
            Self::EOptimal => Box::new(EOptimal),
        }
    }

    /// The criterion a keyword names; an unknown word is an error of `search.criterion`.
    pub(crate) fn of(keyword: &Keyword<Criterion>) -> Result<Self, DesignError> {
        match keyword {
            Keyword::Known(c) => Ok(*c),
            Keyword::Unknown(other) => Err(DesignError::Invalid {
                file: "<config>".into(),
                field: "search.criterion".into(),
                value: other.clone(),
                reason: "must be a_optimal, d_optimal or e_optimal".into(),
            }),
        }
    }
}

impl fmt::Display for Criterion {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}
