//! One module per subcommand: each parses its flags, calls the libraries and prints.
pub mod design;
pub mod fisher;
pub mod flight_fit;
pub mod hull;
pub mod identify;
mod identify_oe;
pub mod simulate;
pub mod steady;
