//! The comet calibration (published gliderflight reference settings): read the log, fit
//! C_d0 and m_g; and the per-dive fit (C_d0 shared, V_g for each of the 18 dives).
//! gliderflight 1.2.1 takes about 0.5-0.7 s for the single fit in Python. The same fits of the
//! forced dynamic model (adaptive integrator; RK4 at 0.5 s). And the log alone: the CSV
//! parsed, and the same numbers taken in as columns. The full Slocum model's flight and
//! identification on the comet raw files.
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

/// The full Slocum model on the comet raw files (the log of `glider flight-log`): one flight
/// without derivatives, and the identification of the six default parameters from the pitch
/// and the depth.
fn comet_rigid(c: &mut Criterion) {
    use glider_flight::rigid::{
        Logged, Plan, RigidConfig, SlocumVehicle, fly_plain, identify_rigid, identify_rigid_per_dive,
    };
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let dbd = root.join("tests/data/comet-2016-174/dbd");
    let options = slocum_log::LogOptions {
        read: slocum_dbd::ReadOptions { cache_dir: Some(dbd.join("cache")), ..Default::default() },
        pitch_scale: 0.86,
        pitch_offset: -0.004,
        ..slocum_log::LogOptions::at(15.0, 54.0)
    };
    let table = slocum_log::build_log(&slocum_dbd::files_in(&dbd).expect("files"), &options).expect("log");
    let (log, _) =
        FlightLog::read(table.to_csv().as_bytes(), "comet", &glider_flight::ColumnMap::default()).expect("reads");
    let vehicle = SlocumVehicle::from_path(&root.join("params/slocum-comet.toml")).expect("vehicle");
    let logged = Logged::from_log(&log, "comet", 1004.0).expect("battery");
    let fitted: Vec<bool> = logged.pressure_dbar.iter().map(|d| (10.0..=35.0).contains(d)).collect();
    let plan = Plan::new(&logged, 0.5, &fitted);
    let mut group = c.benchmark_group("rigid");
    group.sample_size(10);
    group.bench_function("slocum_flight_comet", |b| {
        b.iter(|| fly_plain(&vehicle, black_box(&logged), &plan).expect("flies"))
    });
    group.bench_function("slocum_identify_comet", |b| {
        b.iter(|| {
            identify_rigid(black_box(&log), "comet", &vehicle, &RigidConfig::default(), &NalgebraSvd::new())
                .expect("fits")
        })
    });
    group.bench_function("slocum_identify_comet_per_dive", |b| {
        b.iter(|| {
            identify_rigid_per_dive(black_box(&log), "comet", &vehicle, &RigidConfig::default(), &NalgebraSvd::new())
                .expect("fits")
        })
    });
    group.finish();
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

criterion_group!(benches, comet, comet_log, comet_rigid);
criterion_main!(benches);
