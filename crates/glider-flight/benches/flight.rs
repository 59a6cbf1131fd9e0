//! The comet calibration (published gliderflight reference settings): read the log, fit
//! C_d0 and m_g; and the per-dive fit (C_d0 shared, V_g for each of the 18 dives).
//! gliderflight 1.2.1 takes about 0.5-0.7 s for the single fit in Python. The same fits of the
//! forced dynamic model (adaptive integrator; RK4 at 0.5 s). And the log alone: the CSV
//! parsed, and the same numbers taken in as columns.
use criterion::{Criterion, criterion_group, criterion_main};
use glider_flight::dynamic::Integration;
use glider_flight::profiles::{ProfileRule, detect_profiles, yo_segments};
use glider_flight::{
    DynamicSlocum, FitConfig, FlightLog, FlightParam, calibrate, calibrate_segments, calibrate_segments_with,
    calibrate_with,
};
use lsq_solver::NalgebraSvd;
use std::hint::black_box;

fn comet(c: &mut Criterion) {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/comet-2016-174/comet-2016-174.csv");
    let text = std::fs::read_to_string(&path).expect("comet log");
    let config = FitConfig::comet_reference();
    c.bench_function("flight_fit_comet_read_and_fit", |b| {
        b.iter(|| {
            let log = FlightLog::from_csv_str(black_box(&text), "comet").expect("reads");
            calibrate(&log, &config, &NalgebraSvd::new()).expect("fits")
        })
    });
    let log = FlightLog::from_csv_str(&text, "comet").expect("reads");
    c.bench_function("flight_fit_comet_fit_only", |b| {
        b.iter(|| calibrate(black_box(&log), &config, &NalgebraSvd::new()).expect("fits"))
    });
    let per_dive = FitConfig { fit: vec![FlightParam::Cd0], ..FitConfig::comet_reference() };
    c.bench_function("flight_fit_comet_per_dive", |b| {
        b.iter(|| {
            let segments = yo_segments(&detect_profiles(black_box(&log), &ProfileRule::default()));
            calibrate_segments(&log, &per_dive, FlightParam::Vg, &segments, &NalgebraSvd::new()).expect("fits")
        })
    });
    let mut dynamic = c.benchmark_group("dynamic");
    dynamic.sample_size(10);
    let adaptive = DynamicSlocum::default();
    let rk4 = DynamicSlocum { integration: Integration::Rk4 { dt: 0.5 }, ..adaptive };
    dynamic.bench_function("flight_fit_comet_dynamic", |b| {
        b.iter(|| calibrate_with(&adaptive, black_box(&log), &config, &NalgebraSvd::new()).expect("fits"))
    });
    dynamic.bench_function("flight_fit_comet_dynamic_rk4", |b| {
        b.iter(|| calibrate_with(&rk4, black_box(&log), &config, &NalgebraSvd::new()).expect("fits"))
    });
    dynamic.bench_function("flight_fit_comet_dynamic_per_dive", |b| {
        b.iter(|| {
            let segments = yo_segments(&detect_profiles(black_box(&log), &ProfileRule::default()));
            calibrate_segments_with(&adaptive, &log, &per_dive, FlightParam::Vg, &segments, &NalgebraSvd::new())
                .expect("fits")
        })
    });
    dynamic.finish();
}

/// The comet log taken in alone: the CSV text parsed, and the same numbers as columns
/// (`FlightLog::from_columns`, the Python bindings' path for arrays).
fn comet_log(c: &mut Criterion) {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/comet-2016-174/comet-2016-174.csv");
    let text = std::fs::read_to_string(&path).expect("comet log");
    c.bench_function("flight_log_comet_read_csv", |b| {
        b.iter(|| FlightLog::from_csv_str(black_box(&text), "comet").expect("reads"))
    });
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().expect("a header").split(',').collect();
    let mut columns: Vec<Vec<f64>> = vec![Vec::new(); header.len()];
    for line in lines {
        for (cell, c) in line.split(',').zip(columns.iter_mut()) {
            c.push(if cell.is_empty() { f64::NAN } else { cell.parse().expect("a number") });
        }
    }
    let named: Vec<(&str, &[f64])> = header.iter().copied().zip(columns.iter().map(Vec::as_slice)).collect();
    c.bench_function("flight_log_comet_from_columns", |b| {
        b.iter(|| FlightLog::from_columns(black_box(&named), "comet").expect("reads"))
    });
}

criterion_group!(benches, comet, comet_log);
criterion_main!(benches);
