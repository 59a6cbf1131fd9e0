//! The comet flight log from the deployment's 20 raw files (3.3 MB): reading, interpolating,
//! TEOS-10 density for 13,140 samples, and the CSV written to a file.
use criterion::{Criterion, criterion_group, criterion_main};
use slocum_dbd::ReadOptions;
use slocum_log::{LogOptions, build_log};
use std::hint::black_box;
use std::path::PathBuf;

fn comet(c: &mut Criterion) {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/comet-2016-174/dbd");
    let files = slocum_dbd::files_in(&dir).expect("comet data");
    let options = LogOptions {
        read: ReadOptions { cache_dir: Some(dir.join("cache")), ..ReadOptions::default() },
        pitch_scale: 0.86,
        pitch_offset: -0.004,
        ..LogOptions::at(15.0, 54.0)
    };
    let out = std::env::temp_dir().join(format!("comet-log-bench-{}.csv", std::process::id()));
    c.bench_function("comet_flight_log_20_files_to_csv", |b| {
        b.iter(|| {
            let log = build_log(black_box(&files), &options).expect("log");
            std::fs::write(&out, log.to_csv()).expect("write");
        })
    });
    let _ = std::fs::remove_file(&out);
}

criterion_group!(benches, comet);
criterion_main!(benches);
