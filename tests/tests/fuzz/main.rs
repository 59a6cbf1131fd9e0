//! Fuzzing on stable Rust, bounded in time: every reader (vehicle TOML, schedule CSV,
//! measurement CSV, flight-log CSV, design.toml, Slocum binary files: `dbd`) and every numeric entry point (steady glide, simulation,
//! Fisher information, design, identification, hull) is run on seeded mutations of the example
//! inputs (`harness`), asserting no panic, no hang and no non-finite number in a successful
//! result. docs/reliability.md says what is fuzzed and for how long.
//!
//! Inputs of several parts (a vehicle file, a schedule, arguments) are joined by `#---` lines;
//! arguments are `key = value` lines. Runs whose size is bounded by limits tested elsewhere
//! (durations, sample counts, grid sizes) are skipped above a small size, so that a case takes
//! milliseconds.
mod dbd;
mod harness;
mod targets;

use harness::{Target, fuzz, join};

const VEHICLE: &str = include_str!("../../../params/report-glider.toml");
const SCHEDULE: &str = include_str!("../../../examples/pulses.csv");
const MEASUREMENTS: &str = include_str!("../../fixtures/fuzz/meas.csv");
const DESIGN: &str = include_str!("../../fixtures/fuzz/design-small.toml");
/// 120 rows of the comet flight log (the start of the mission and a stretch with ADCP speeds).
const FLIGHT_LOG: &str = include_str!("../../fixtures/fuzz/flight-log.csv");

fn run(name: &'static str, seeds: Vec<String>, run: harness::Run) {
    let cases = fuzz(&Target { name, seeds, run });
    assert!(cases > 0, "{name}: no case ran");
}

#[test]
fn vehicle_toml() {
    run("vehicle TOML", vec![VEHICLE.into()], targets::vehicle);
}

#[test]
fn schedule_csv() {
    run("schedule CSV", vec![SCHEDULE.into()], targets::schedule);
}

#[test]
fn measurement_csv() {
    run("measurement CSV", vec![MEASUREMENTS.into()], targets::measurements);
}

#[test]
fn flight_log_csv() {
    run("flight-log CSV", vec![FLIGHT_LOG.into()], targets::flight_log);
}

#[test]
fn design_toml() {
    run("design.toml", vec![DESIGN.into(), String::new()], targets::design_config);
}

#[test]
fn steady() {
    let args = "glide_angle_deg = -30\nspeed = 0.4\n";
    run("steady", vec![join(&[VEHICLE, args])], targets::steady);
}

#[test]
fn simulate() {
    let adaptive =
        "duration = 120\nglide_angle_deg = -30\nspeed = 0.4\nrtol = 1e-8\natol = 1e-9\noutput_interval = 1\n";
    let rk4 = "duration = 120\nglide_angle_deg = -30\nspeed = 0.4\nrk4_dt = 0.5\noutput_interval = 0.5\n";
    run("simulate", vec![join(&[VEHICLE, SCHEDULE, adaptive]), join(&[VEHICLE, SCHEDULE, rk4])], targets::simulate);
}

#[test]
fn fisher() {
    let args = "duration = 250\nsample_interval = 1\nnoise_omega2 = 1e-3\nnoise_v1 = 5e-3\nnoise_v3 = 5e-3\nglide_angle_deg = -30\nspeed = 0.4\n";
    run("fisher", vec![join(&[VEHICLE, SCHEDULE, args])], targets::fisher);
}

#[test]
fn design() {
    run("design", vec![join(&[VEHICLE, DESIGN])], targets::design);
}

#[test]
fn identify() {
    let ee = "method = 0\nsg_half_width = 5\nsg_degree = 3\nlags = 10\n";
    let oe = "method = 1\nmax_iterations = 3\nlags = 10\n";
    run(
        "identify",
        vec![join(&[VEHICLE, SCHEDULE, MEASUREMENTS, ee]), join(&[VEHICLE, SCHEDULE, MEASUREMENTS, oe])],
        targets::identify,
    );
}

#[test]
fn hull() {
    let hulke = "a = 0.042\nb = 0.688\nc = 0.1\nd = 0.085\nn = 3\ntheta_deg = 25\nspeed = 0.5\nrho = 1005\nmu = 1.33e-3\ny_plus = 2.4\n";
    run("hull", vec![hulke.into()], targets::hull);
}
