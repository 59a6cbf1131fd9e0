//! The comet log made from the deployment's 20 raw files reproduces the log its author made
//! (crates/glider-flight/tests/data/comet-2016-174/comet-2016-174.csv, from gliderflight 1.2.1; MIT).
use slocum_dbd::ReadOptions;
use slocum_log::{LogOptions, build_log};
use std::path::PathBuf;

fn data() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/comet-2016-174")
}

fn comet_files() -> Vec<PathBuf> {
    slocum_dbd::files_in(&data().join("dbd")).unwrap()
}

/// The author's log: rows of (time, pressure, pitch, buoyancy, density).
fn reference() -> Vec<[f64; 5]> {
    let text = std::fs::read_to_string(
        data().join("../../../crates/glider-flight/tests/data/comet-2016-174/comet-2016-174.csv"),
    )
    .unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next().unwrap(), "time_s,pressure_bar,pitch_rad,buoyancy_change_cc,density_kg_m3,u_adcp_m_s");
    lines
        .map(|l| {
            let f: Vec<f64> = l.split(',').take(5).map(|x| x.parse().unwrap()).collect();
            [f[0], f[1], f[2], f[3], f[4]]
        })
        .collect()
}

#[test]
fn the_comet_log_is_reproduced_from_the_raw_files() {
    let options = LogOptions {
        read: ReadOptions { cache_dir: Some(data().join("dbd/cache")), ..ReadOptions::default() },
        pitch_scale: 0.86,
        pitch_offset: -0.004,
        ..LogOptions::at(15.0, 54.0)
    };
    let log = build_log(&comet_files(), &options).unwrap();
    let r = reference();
    assert_eq!(log.time_s.len(), r.len());
    assert_eq!(log.engine, "m_ballast_pumped");
    assert_eq!(log.dropped_no_timestamp, 1);
    let mut worst = [0.0f64; 5];
    for (i, row) in r.iter().enumerate() {
        let ours =
            [log.time_s[i], log.pressure_bar[i], log.pitch_rad[i], log.buoyancy_change_cc[i], log.density_kg_m3[i]];
        for k in 0..4 {
            let rel = (ours[k] - row[k]).abs() / row[k].abs().max(f64::MIN_POSITIVE);
            worst[k] = worst[k].max(if ours[k] == row[k] { 0.0 } else { rel });
        }
        worst[4] = worst[4].max((ours[4] - row[4]).abs());
    }
    // Required: time, pressure, pitch and buoyancy to 1e-9 relative, density within 1e-3
    // kg/m^3. Achieved: all five columns bit for bit (the author's density comes from GSW-C
    // through GSW-Python; ours from the same TEOS-10 polynomials, see the seawater crate).
    assert!(worst[..4].iter().all(|&w| w <= 1e-9), "relative differences {worst:?}");
    assert!(worst[4] <= 1e-3, "density differs by up to {} kg/m^3", worst[4]);
    assert_eq!(worst, [0.0; 5], "time, pressure, pitch, buoyancy (relative), density (kg/m^3)");
}

#[test]
fn the_engine_can_be_named_and_options_are_checked() {
    let read = ReadOptions { cache_dir: Some(data().join("dbd/cache")), ..ReadOptions::default() };
    let files: Vec<PathBuf> = comet_files().into_iter().take(2).collect();
    let o = LogOptions { read: read.clone(), engine: Some("m_de_oil_vol".into()), ..LogOptions::at(15.0, 54.0) };
    let log = build_log(&files, &o).unwrap();
    assert_eq!(log.engine, "m_de_oil_vol");
    assert!(log.buoyancy_change_cc.iter().all(|&v| v == 0.0));
    let o = LogOptions { read, ..LogOptions::at(15.0, 95.0) };
    assert_eq!(build_log(&files, &o).unwrap_err().to_string(), "lat = 95 is outside -90..=90 deg");
}
