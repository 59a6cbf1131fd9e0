//! `glider`: steady glides, simulation and the experiment-design and identification tools
//! for underwater gliders. Every command explains itself with `--help`.
use clap::{CommandFactory, FromArgMatches, Parser, Subcommand};

/// `println!` that returns the write error instead of panicking: a reader that closes the pipe
/// early (`glider ... | head`) then ends the program quietly (see `main`).
macro_rules! outln {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        writeln!(std::io::stdout().lock(), $($arg)*)
    }};
}

mod cmd;
mod common;
mod observe;
mod outputs;
mod plot;

/// Underwater-glider dynamics, input design and parameter identification.
#[derive(Debug, Parser)]
#[command(name = "glider", version, about, long_about = None, propagate_version = true)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Steady glide at a given glide-path angle and speed (or excess mass), with the internal
    /// mass configuration that holds it.
    Steady(cmd::steady::Args),
    /// Simulate the twin-engine glider under a ballast schedule from the steady glide, in the
    /// vertical plane or in 6-DOF (`--model six-dof`); writes the trajectory as CSV.
    Simulate(cmd::simulate::Args),
    /// Fisher information of an input schedule: exact sensitivities, Cramer-Rao bounds and the
    /// A/D/E-optimal design criteria.
    Fisher(cmd::fisher::Args),
    /// Optimal input design (dynamic programming over stages + gradient refinement) and the
    /// conventional baseline; `--out-optimal`/`--out-conventional` write the schedules.
    Design(cmd::design::Args),
    /// Steady-state flight-model calibration of a real glider log (Merckelbach et al. 2019):
    /// fitted constants, standard errors, the K form and a figure.
    FlightFit(Box<cmd::flight_fit::Args>),
    /// Apply a flight-fit calibration (its --toml-out file) to a log: the flight along the
    /// mission and the vertical water velocity.
    FlightModel(cmd::flight_model::Args),
    /// Myring hull: dimensions, hydrostatics, added mass, ITTC meshing numbers, STL and SVG.
    Hull(cmd::hull::Args),
    /// Slocum binary files (.dbd/.ebd/... and compressed .dcd/.ecd/...): what they hold, and
    /// their sensors as CSV.
    Dbd(cmd::dbd::Args),
    /// The flight-fit input log made from Slocum binary files (CTD samples, pitch, engine,
    /// TEOS-10 in-situ density, and the pitch battery's position where the files log it).
    FlightLog(cmd::flight_log::Args),
    /// Identify the hydrodynamic coefficients from measured (Omega2, v1, v3): the report's
    /// equation error (biased under noise) or output error (maximum likelihood), with
    /// conventional and colored-residual standard errors; with --model slocum, a Slocum's
    /// rigid-body model from its own log (pitch predicted from the battery and the pump).
    Identify(Box<cmd::identify::Args>),
}

/// The command line with negative numbers accepted as values everywhere: every flag that
/// takes exactly one value takes one starting with `-` (`--speed -0.4`, `--rtol -1e-3`; clap's
/// own negative-number test does not know exponents), so it reaches the flag's own range check
/// instead of clap's "unexpected argument". A flag given as the value is then refused by the
/// value's parser, naming the flag.
fn command() -> clap::Command {
    fn hyphen_values(c: clap::Command) -> clap::Command {
        c.mut_args(|a| {
            let one = a.get_num_args().is_none_or(|r| r.min_values() == 1 && r.max_values() == 1);
            if a.get_long().is_some() && a.get_action().takes_values() && one { a.allow_hyphen_values(true) } else { a }
        })
        .mut_subcommands(hyphen_values)
    }
    hyphen_values(Cli::command())
}

fn main() {
    outputs::install_signal_handler();
    let cli = Cli::from_arg_matches(&command().get_matches()).unwrap_or_else(|e| e.exit());
    let result = match cli.command {
        Command::Steady(a) => cmd::steady::run(a),
        Command::Simulate(a) => cmd::simulate::run(a),
        Command::Fisher(a) => cmd::fisher::run(a),
        Command::Design(a) => cmd::design::run(a),
        Command::FlightFit(a) => cmd::flight_fit::run(*a),
        Command::FlightModel(a) => cmd::flight_model::run(a),
        Command::Hull(a) => cmd::hull::run(a),
        Command::Identify(a) => cmd::identify::run(*a),
        Command::Dbd(a) => cmd::dbd::run(a),
        Command::FlightLog(a) => cmd::flight_log::run(a),
    };
    if let Err(e) = result {
        // A reader that closed the pipe early (`glider ... | head`) has what it wanted.
        let closed_pipe = e
            .chain()
            .any(|c| c.downcast_ref::<std::io::Error>().is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe));
        if closed_pipe {
            std::process::exit(0);
        }
        eprintln!("error: {}", common::one_line(&e));
        std::process::exit(1);
    }
}
