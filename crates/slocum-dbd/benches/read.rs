//! Reading the 20 comet files (10 flight, 10 science; 3.3 MB) for the sensors of the flight
//! log, with the sensor lists from the cache folder.
use criterion::{Criterion, criterion_group, criterion_main};
use slocum_dbd::{Mission, ReadOptions, files_in};
use std::hint::black_box;
use std::path::PathBuf;

fn comet() -> (Vec<PathBuf>, PathBuf) {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/comet-2016-174/dbd");
    (files_in(&dir).expect("comet data"), dir.join("cache"))
}

fn read(c: &mut Criterion) {
    let (files, cache) = comet();
    let names = [
        "sci_ctd41cp_timestamp",
        "sci_water_pressure",
        "sci_water_cond",
        "sci_water_temp",
        "m_pitch",
        "m_ballast_pumped",
    ];
    c.bench_function("comet_20_files_6_sensors", |b| {
        b.iter(|| {
            let opts = ReadOptions { cache_dir: Some(cache.clone()), ..ReadOptions::default() };
            let mut m = Mission::open(black_box(&files), opts).expect("open");
            black_box(m.series(&names).expect("read"))
        })
    });
}

criterion_group!(benches, read);
criterion_main!(benches);
