//! Placeholder: this crate's implementation arrives with its issue.
