//! The 20 raw files of the comet deployment (tests/data/comet-2016-174, MIT) read as dbdreader
//! reads them: counts, sums and 25 samples per sensor of `dbdreader-reference.json`, written
//! by dbdreader 0.6.3 (L. Merckelbach; see that folder's README).
use slocum_dbd::{Computer, Mission, ReadOptions};
use std::path::PathBuf;

fn comet() -> Mission {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/comet-2016-174/dbd");
    let files = slocum_dbd::files_in(&dir).unwrap();
    assert_eq!(files.len(), 20);
    Mission::open(&files, ReadOptions { cache_dir: Some(dir.join("cache")), ..ReadOptions::default() }).unwrap()
}

#[test]
fn segments_pair_flight_and_science_files() {
    let m = comet();
    let segs = m.segments();
    assert_eq!(segs.len(), 10);
    for s in &segs {
        assert_eq!((s.flight.len(), s.science.len()), (1, 1), "{}", s.name);
        assert_eq!(m.files()[s.flight[0]].kind.computer, Computer::Flight);
    }
    assert_eq!(segs[0].name, "comet-2016-174-5-0");
    // Science sensors come from the science files even though the flight files log them too.
    assert_eq!(m.source("sci_water_pressure"), Some(Computer::Science));
    assert_eq!(m.source("m_pitch"), Some(Computer::Flight));
}

#[test]
fn values_agree_with_dbdreader() {
    let reference: serde_json::Value =
        serde_json::from_str(include_str!("../../../tests/data/comet-2016-174/dbdreader-reference.json")).unwrap();
    let sensors = reference["sensors"].as_object().unwrap();
    let names: Vec<&str> = sensors.keys().map(String::as_str).collect();
    let mut m = comet();
    let series = m.series(&names).unwrap();
    for s in &series {
        let r = &sensors[&s.name];
        assert_eq!(s.value.len() as u64, r["n"].as_u64().unwrap(), "{}", s.name);
        for sample in r["samples"].as_array().unwrap() {
            let i = sample[0].as_u64().unwrap() as usize;
            let (t, v) = (number(&sample[1]), number(&sample[2]));
            assert_eq!(s.time[i], t, "{} time {i}", s.name);
            // Positions differ by the rounding of the NMEA conversion at most.
            let tol = if s.units == "deg" { 1e-13 * v.abs() } else { 0.0 };
            assert!((s.value[i] - v).abs() <= tol, "{} value {i}: {} vs {v}", s.name, s.value[i]);
        }
        let sum: f64 = s.value.iter().sum();
        let r_sum = number(&r["sum"]);
        assert!((sum - r_sum).abs() <= 1e-12 * r_sum.abs().max(1.0), "{} sum {sum} vs {r_sum}", s.name);
    }
}

/// A number written as text (read by Rust's exact decimal parser).
fn number(v: &serde_json::Value) -> f64 {
    v.as_str().unwrap().parse().unwrap()
}
