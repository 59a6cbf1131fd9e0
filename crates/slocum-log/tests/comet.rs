//! The comet log made from the deployment's 20 raw files reproduces the log its author made
//! (crates/glider-flight/tests/data/comet-2016-174/comet-2016-174.csv, from gliderflight 1.2.1; MIT).
use slocum_dbd::{Mission, ReadOptions};
use slocum_log::{CTD_TIME, FlightLogTable, LogOptions, build_log};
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

fn comet_options() -> LogOptions {
    LogOptions {
        read: ReadOptions { cache_dir: Some(data().join("dbd/cache")), ..ReadOptions::default() },
        pitch_scale: 0.86,
        pitch_offset: -0.004,
        ..LogOptions::at(15.0, 54.0)
    }
}

/// `v(t)` at `x` by a linear walk, written apart from `slocum_dbd::interpolate`: the weighted
/// mean of the two neighbours, the first or last value beyond the span.
fn interpolated(t: &[f64], v: &[f64], x: f64) -> f64 {
    let n = t.len();
    if x <= t[0] {
        return v[0];
    }
    if x >= t[n - 1] {
        return v[n - 1];
    }
    let mut j = 0;
    while t[j + 1] <= x {
        j += 1;
    }
    let w = (x - t[j]) / (t[j + 1] - t[j]);
    (1.0 - w) * v[j] + w * v[j + 1]
}

/// The comet files log the pitch battery (`m_battpos`, inches): the log carries it in metres,
/// interpolated onto the CTD samples as the engine is, written after the other columns.
#[test]
fn the_battery_position_is_logged_in_metres() {
    let options = comet_options();
    let files = comet_files();
    let log = build_log(&files, &options).unwrap();
    let battery = log.battery_position_m.as_ref().expect("the comet files log m_battpos");
    assert_eq!(battery.len(), log.time_s.len());

    // Independently: the CTD's cycles and m_battpos as read by slocum-dbd, our own walk.
    let mut m = Mission::open(&files, options.read.clone()).unwrap();
    let s = m.series(&["sci_ctd41cp_timestamp", "m_battpos"]).unwrap();
    let (ctd, battpos) = (&s[0], &s[1]);
    assert_eq!(battpos.units, "in");
    assert!(battpos.value.len() > 1000, "{} m_battpos values", battpos.value.len());
    let at: Vec<f64> = (0..ctd.value.len()).filter(|&i| ctd.value[i] > 0.0).map(|i| ctd.time[i]).collect();
    assert_eq!(at.len(), log.time_s.len());
    let n = at.len();
    let mut checked = 0;
    for i in [0, 1, 2, 100, 1000, n / 3, n / 2, 2 * n / 3, n - 2, n - 1].into_iter().chain((0..n).step_by(7)) {
        let expected = 0.0254 * interpolated(&battpos.time, &battpos.value, at[i]);
        let diff = (battery[i] - expected).abs();
        assert!(diff <= 1e-15 * expected.abs(), "row {i}: {} m, expected {expected} m", battery[i]);
        checked += 1;
    }
    assert!(checked > 1000);
    // A plausible range (comet: 1.6 to 36.7 mm forward), and it moves.
    let (lo, hi) = battery.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
    assert!(lo > -0.05 && hi < 0.05 && hi > lo, "battery position {lo}..{hi} m");

    // The CSV: the column after the existing ones, every value read back exactly.
    let csv = log.to_csv();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "time_s,pressure_bar,pitch_rad,buoyancy_change_cc,density_kg_m3,battery_position_m"
    );
    for (i, line) in lines.enumerate() {
        let cells: Vec<&str> = line.split(',').collect();
        assert_eq!(cells.len(), 6, "line {}", i + 2);
        assert_eq!(cells[5].parse::<f64>().unwrap().to_bits(), battery[i].to_bits(), "line {}", i + 2);
        assert_eq!(cells[3].parse::<f64>().unwrap().to_bits(), log.buoyancy_change_cc[i].to_bits());
    }
}

/// Files that do not log `m_battpos` give no battery column. The science files alone cannot
/// make a log (`m_pitch` is the flight computer's), so the flight files are read through a
/// copy of their sensor list in which `m_battpos` has another name: the same bytes, decoded
/// the same way, with no sensor of that name.
#[test]
fn files_without_m_battpos_give_no_battery_column() {
    let science: Vec<PathBuf> =
        comet_files().into_iter().filter(|f| f.extension().is_some_and(|e| e == "ebd")).collect();
    let e = build_log(&science, &comet_options()).unwrap_err();
    assert_eq!(e.to_string(), "sensor m_pitch is in none of the files read");

    let cache = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("no-battpos-cache-{}", std::process::id()));
    std::fs::create_dir_all(&cache).unwrap();
    for name in ["11d38bfd.cac", "9e3250d8.cac"] {
        let text = std::fs::read_to_string(data().join("dbd/cache").join(name)).unwrap();
        let renamed = text.replace(" m_battpos in\n", " m_battpox in\n");
        assert_eq!(renamed != text, name == "11d38bfd.cac");
        std::fs::write(cache.join(name), renamed).unwrap();
    }
    let files: Vec<PathBuf> = comet_files().into_iter().take(4).collect();
    let with = build_log(&files, &comet_options()).unwrap();
    let options = LogOptions {
        read: ReadOptions { cache_dir: Some(cache.clone()), ..ReadOptions::default() },
        ..comet_options()
    };
    let without = build_log(&files, &options).unwrap();
    std::fs::remove_dir_all(&cache).unwrap();
    assert!(with.battery_position_m.is_some());
    assert_eq!(without.battery_position_m, None);
    assert_eq!(FlightLogTable { battery_position_m: None, ..with.clone() }, without);
    let csv = without.to_csv();
    assert!(csv.starts_with("time_s,pressure_bar,pitch_rad,buoyancy_change_cc,density_kg_m3\n"));
    assert!(csv.lines().all(|l| l.split(',').count() == 5));
    // The CSV with the column is the one without it, each line extended by its cell.
    let battery = with.battery_position_m.as_ref().unwrap();
    for (i, (a, b)) in with.to_csv().lines().skip(1).zip(csv.lines().skip(1)).enumerate() {
        assert_eq!(a, format!("{b},{:?}", battery[i]));
    }

    // The `None` branch on a table built by hand.
    let table = FlightLogTable {
        time_s: vec![1.0, 2.0],
        pressure_bar: vec![0.5, 0.25],
        pitch_rad: vec![-0.4, 0.1],
        buoyancy_change_cc: vec![-200.0, 200.0],
        density_kg_m3: vec![1004.5, 1005.0],
        battery_position_m: None,
        engine: "m_ballast_pumped".into(),
        ctd_timestamp: "sci_ctd41cp_timestamp".into(),
        dropped_no_timestamp: 0,
        dropped_bad_time: 0,
        dropped_no_flight: 0,
        skipped_files: vec![],
        partial_files: vec![],
        files: vec![],
    };
    assert_eq!(
        table.to_csv(),
        "time_s,pressure_bar,pitch_rad,buoyancy_change_cc,density_kg_m3\n1.0,0.5,-0.4,-200.0,1004.5\n\
         2.0,0.25,0.1,200.0,1005.0\n"
    );
    let table = FlightLogTable { battery_position_m: Some(vec![0.0127, -0.00254]), ..table };
    assert_eq!(
        table.to_csv(),
        "time_s,pressure_bar,pitch_rad,buoyancy_change_cc,density_kg_m3,battery_position_m\n\
         1.0,0.5,-0.4,-200.0,1004.5,0.0127\n2.0,0.25,0.1,200.0,1005.0,-0.00254\n"
    );
}

/// A glider with an RBR legato CTD logs `sci_rbrctd_timestamp` where a Sea-Bird one logs
/// `sci_ctd41cp_timestamp` (the water sensors are the same): the comet files with their
/// sensor lists renamed so give the same log, its rows on the RBR timestamp.
#[test]
fn an_rbr_ctd_timestamp_gives_the_same_log() {
    let dir = std::env::temp_dir().join(format!("slocum-log-rbr-{}", std::process::id()));
    let cache = dir.join("cache");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&cache).unwrap();
    for e in std::fs::read_dir(data().join("dbd/cache")).unwrap() {
        let p = e.unwrap().path();
        let text = std::fs::read_to_string(&p).unwrap();
        std::fs::write(
            cache.join(p.file_name().unwrap()),
            text.replace("sci_ctd41cp_timestamp", "sci_rbrctd_timestamp"),
        )
        .unwrap();
    }
    let mut files = Vec::new();
    for f in comet_files() {
        let to = dir.join(f.file_name().unwrap());
        std::fs::copy(&f, &to).unwrap();
        files.push(to);
    }
    let seabird = build_log(&comet_files(), &comet_options()).unwrap();
    let mut options = comet_options();
    options.read.cache_dir = Some(cache);
    let rbr = build_log(&files, &options).unwrap();
    assert_eq!((seabird.ctd_timestamp.as_str(), rbr.ctd_timestamp.as_str()), (CTD_TIME, "sci_rbrctd_timestamp"));
    assert_eq!(rbr.to_csv(), seabird.to_csv());
    let _ = std::fs::remove_dir_all(&dir);
}
