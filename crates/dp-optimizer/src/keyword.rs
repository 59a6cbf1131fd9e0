//! A keyword of the configuration as it was written: one of the values it names, or a word
//! that is none of them, kept so that validation refuses it with the file, the key and the value
//! in the words of every other key (not as a parse error of the TOML).
use serde::de::{DeserializeOwned, IntoDeserializer};
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use std::fmt;

/// A keyword setting: a known value of `T` (a unit-variant serde enum) or an unknown word.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Keyword<T> {
    /// A value `T` names.
    Known(T),
    /// A word that names no value of `T`, as written.
    Unknown(String),
}

impl<T> Keyword<T> {
    /// The known value, if the word names one.
    pub fn known(&self) -> Option<&T> {
        match self {
            Self::Known(t) => Some(t),
            Self::Unknown(_) => None,
        }
    }
}

impl<T> From<T> for Keyword<T> {
    fn from(t: T) -> Self {
        Self::Known(t)
    }
}

impl<T: DeserializeOwned> Keyword<T> {
    /// The keyword of a word: the value of `T` it spells, or the word itself.
    pub fn parse(word: &str) -> Self {
        let value: Result<T, serde::de::value::Error> = T::deserialize(word.into_deserializer());
        value.map_or_else(|_| Self::Unknown(word.to_string()), Self::Known)
    }
}

impl<'de, T: DeserializeOwned> Deserialize<'de> for Keyword<T> {
    /// Reads a string (anything else is the string's type error) and parses it.
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let word = String::deserialize(d)?;
        Ok(Self::parse(&word))
    }
}

impl<T: Serialize> Serialize for Keyword<T> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Self::Known(t) => t.serialize(s),
            Self::Unknown(word) => word.serialize(s),
        }
    }
}

impl<T: fmt::Display> fmt::Display for Keyword<T> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Known(t) => t.fmt(f),
            Self::Unknown(word) => f.write_str(word),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Criterion, Space};

    /// The configuration's spellings name their values; any other word is kept as written.
    #[test]
    fn words_are_parsed_or_kept() {
        assert_eq!(Keyword::parse("report-grid"), Keyword::Known(Space::ReportGrid));
        assert_eq!(Keyword::parse("physical"), Keyword::Known(Space::Physical));
        assert_eq!(Keyword::parse("e_optimal"), Keyword::Known(Criterion::EOptimal));
        let odd: Keyword<Criterion> = Keyword::parse("b_optimal");
        assert_eq!(odd, Keyword::Unknown("b_optimal".into()));
        assert_eq!(odd.to_string(), "b_optimal");
        assert_eq!(Keyword::from(Space::ReportGrid).to_string(), "report-grid");
    }
}
