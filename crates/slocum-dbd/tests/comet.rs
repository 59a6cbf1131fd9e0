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

/// A folder `tag` with a copy of the first comet science file and an empty cache folder: the
/// shipped files' folder, the copy, the cache folder and the folder.
fn science_copy(tag: &str) -> (PathBuf, PathBuf, PathBuf, PathBuf) {
    let src = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/comet-2016-174/dbd");
    let dir = std::env::temp_dir().join(format!("dbd-{tag}-{}", std::process::id()));
    let cache = dir.join("cache");
    std::fs::create_dir_all(&cache).unwrap();
    let ebd = dir.join("comet-2016-174-05-000.ebd");
    std::fs::copy(src.join("comet-2016-174-05-000.ebd"), &ebd).unwrap();
    (src, ebd, cache, dir)
}

/// Reliability round 2, item 4: a cache naming one sensor twice was accepted (and the first
/// line's column exported under the name); lines beyond `total_num_sensors` were ignored. Both
/// are errors naming the cache file and the line.
#[test]
fn a_cache_that_names_a_sensor_twice_or_has_extra_lines_is_refused() {
    let (src, ebd, cache, dir) = science_copy("cache-check");
    let text = std::fs::read_to_string(src.join("cache/9e3250d8.cac")).unwrap();
    let cac = cache.join("9e3250d8.cac");
    let open = || slocum_dbd::DbdFile::open(&ebd, Some(&cache)).map(|_| ()).map_err(|e| e.to_string());
    // Line 3 renamed to the sensor of line 2.
    let twice = text.replace("sci_badd_n_tries_to_connect nodim", "sci_badd_finished nodim");
    std::fs::write(&cac, &twice).unwrap();
    assert_eq!(
        open().unwrap_err(),
        format!("{}: sensor list line 3: sensor sci_badd_finished is listed again (first on line 2)", cac.display())
    );
    let last = text.lines().last().unwrap();
    std::fs::write(&cac, format!("{text}{last}\n")).unwrap();
    assert_eq!(
        open().unwrap_err(),
        format!(
            "{}: sensor list line 85: the cache has more lines than the 84 sensors of the header's total_num_sensors \
             (the data file {})",
            cac.display(),
            ebd.display()
        )
    );
    // Trailing blank lines are not lines of a list; the cache as shipped reads.
    std::fs::write(&cac, format!("{text}\n\n")).unwrap();
    assert_eq!(open(), Ok(()));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Reliability round 2, item 5: a cache entry that is a folder, a FIFO or a link to nothing
/// said the cache "is not in" the folder, and a header's wrong `sensors_per_cycle` was blamed
/// on the cache; both now name what is wrong and where.
#[test]
fn cache_entries_that_are_not_files_and_header_counts_are_named() {
    let (src, ebd, cache, dir) = science_copy("cache-kinds");
    let cac = cache.join("9e3250d8.cac");
    let open = |file: &PathBuf| slocum_dbd::DbdFile::open(file, Some(&cache)).map(|_| ()).map_err(|e| e.to_string());
    let want = |what: &str| {
        format!(
            "{}: the sensor-list cache of {} (sensor_list_crc 9e3250d8) is {what}, not a cache file",
            cac.display(),
            ebd.display()
        )
    };
    std::fs::create_dir(&cac).unwrap();
    assert_eq!(open(&ebd).unwrap_err(), want("a folder"));
    std::fs::remove_dir(&cac).unwrap();
    std::os::unix::fs::symlink(dir.join("nowhere.cac"), &cac).unwrap();
    assert_eq!(open(&ebd).unwrap_err(), want("a link to nothing"));
    std::fs::remove_file(&cac).unwrap();
    assert!(std::process::Command::new("mkfifo").arg(&cac).status().unwrap().success());
    assert_eq!(open(&ebd).unwrap_err(), want("not a regular file"));
    std::fs::remove_file(&cac).unwrap();
    // The header says 83 written sensors where the cache marks 84.
    std::fs::copy(src.join("cache/9e3250d8.cac"), &cac).unwrap();
    let mut bytes = std::fs::read(&ebd).unwrap();
    let at = bytes.windows(22).position(|w| w == b"sensors_per_cycle:    ").unwrap() + 22;
    bytes[at..at + 2].copy_from_slice(b"83");
    let wrong = dir.join("wrong-count.ebd");
    std::fs::write(&wrong, &bytes).unwrap();
    assert_eq!(
        open(&wrong).unwrap_err(),
        format!(
            "{}: sensor list line 84: 84 sensors are marked as written (T) but the header of {} says 83 per cycle",
            cac.display(),
            wrong.display()
        )
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
