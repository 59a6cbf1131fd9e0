//! One module per subcommand: each parses its flags, calls the libraries and prints.
pub mod dbd;
pub mod design;
pub mod fisher;
pub mod flight_fit;
pub mod flight_log;
pub mod flight_model;
pub mod hull;
pub mod identify;
pub mod noise;
pub mod simulate;
pub mod steady;
