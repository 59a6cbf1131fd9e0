//! `glider dbd info`, `glider dbd export` and `glider flight-log` on the comet raw files
//! (tests/data/comet-2016-174, MIT): the reproduced comet log, the CSV layouts, and one-line
//! errors that name the file, the offset or the cache folder.
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn glider(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_glider")).args(args).output().expect("run glider")
}

fn data() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/comet-2016-174")
}

fn files() -> Vec<String> {
    let mut f: Vec<String> = std::fs::read_dir(data().join("dbd"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file())
        .map(|p| p.display().to_string())
        .collect();
    f.sort();
    f
}

fn cache() -> String {
    data().join("dbd/cache").display().to_string()
}

fn temp(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!("glider-dbd-{}-{name}", std::process::id()))
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn flight_log_reproduces_the_comet_csv() {
    let out = temp("comet.csv");
    let mut args = vec!["flight-log".to_string()];
    args.extend(files());
    let out_s = out.display().to_string();
    let c = cache();
    args.extend(
        [
            "--cache-dir",
            &c,
            "--pitch-scale",
            "0.86",
            "--pitch-offset",
            "-0.004",
            "--lon",
            "15",
            "--lat",
            "54",
            "--out",
            &out_s,
            "--json",
        ]
        .map(String::from),
    );
    let o = glider(&args.iter().map(String::as_str).collect::<Vec<_>>());
    assert!(o.status.success(), "{}", stderr(&o));
    let summary: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(summary["rows"], 13140);
    assert_eq!(summary["engine"], "m_ballast_pumped");
    let ours = std::fs::read_to_string(&out).unwrap();
    let _ = std::fs::remove_file(&out);
    let reference = std::fs::read_to_string(
        data().join("../../../crates/glider-flight/tests/data/comet-2016-174/comet-2016-174.csv"),
    )
    .unwrap();
    // The reference has a sixth column (ADCP speed, not from these files), ours the battery
    // position (m_battpos, which the reference does not carry); the first five agree to the
    // last bit (required: 1e-9 relative, density 1e-3 kg/m^3).
    let numbers = |l: &str| l.split(',').take(5).map(|x| x.parse::<f64>().unwrap()).collect::<Vec<f64>>();
    let (mut got, mut expected) = (ours.lines(), reference.lines());
    assert_eq!(got.next(), Some("time_s,pressure_bar,pitch_rad,buoyancy_change_cc,density_kg_m3,battery_position_m"));
    assert!(expected.next().unwrap().starts_with("time_s,pressure_bar,pitch_rad,buoyancy_change_cc,density_kg_m3,"));
    let (got, expected): (Vec<&str>, Vec<&str>) = (got.collect(), expected.collect());
    assert_eq!(got.len(), expected.len());
    for (i, (g, e)) in got.iter().zip(&expected).enumerate() {
        assert_eq!(numbers(g), numbers(e), "row {}", i + 1);
    }
}

#[test]
fn export_rows_and_sync_layouts() {
    let f = files();
    let c = cache();
    let mut args: Vec<&str> = vec!["dbd", "export"];
    args.extend(f.iter().map(String::as_str));
    args.extend(["--cache-dir", &c, "--sensors", "m_pitch,sci_water_pressure"]);
    let o = glider(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8(o.stdout).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("time_s,m_pitch,sci_water_pressure"));
    // dbdreader: 3043 m_pitch values (flight files) and 13141 sci_water_pressure values
    // (science files), in cycles that never coincide.
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.iter().filter(|r| !r[1].is_empty()).count(), 3043);
    assert_eq!(rows.iter().filter(|r| !r[2].is_empty()).count(), 13141);
    assert_eq!(rows.len(), 3043 + 13141);
    let t: Vec<f64> = rows.iter().map(|r| r[0].parse().unwrap()).collect();
    assert!(t.windows(2).all(|w| w[0] <= w[1]), "rows in time order");

    // With the first cycle of each file kept: one more value per flight file (dbdreader with
    // skip_initial_line=False gives 3053 too).
    let mut keep = args.clone();
    keep.push("--keep-initial-line");
    let o = glider(&keep);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8(o.stdout).unwrap();
    let pitch = text.lines().skip(1).filter(|l| !l.split(',').nth(1).unwrap().is_empty()).count();
    assert_eq!(pitch, 3053);

    args.extend(["--sync", "sci_water_pressure"]);
    let o = glider(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8(o.stdout).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("time_s,sci_water_pressure,m_pitch"));
    assert_eq!(lines.count(), 13141);
}

#[test]
fn info_lists_segments_and_sensors() {
    let f = files();
    let c = cache();
    let mut args: Vec<&str> = vec!["dbd", "info"];
    args.extend(f.iter().map(String::as_str));
    args.extend(["--cache-dir", &c, "--json"]);
    let o = glider(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["files"].as_array().unwrap().len(), 20);
    assert_eq!(v["segments"].as_array().unwrap().len(), 10);
    assert_eq!(v["segments"][0]["segment"], "comet-2016-174-5-0");
    let pitch = v["sensors"].as_array().unwrap().iter().find(|s| s["name"] == "m_pitch").unwrap();
    assert_eq!((pitch["units"].as_str(), pitch["bytes"].as_u64()), (Some("rad"), Some(4)));
}

#[test]
fn missing_cache_and_unreadable_files_are_one_line_errors_and_write_nothing() {
    let f = files();
    let dbd = &f[0];
    let empty = temp("empty-cache");
    std::fs::create_dir_all(&empty).unwrap();
    let out = temp("never.csv");
    let (e, o) = (empty.display().to_string(), out.display().to_string());
    let r = glider(&["dbd", "export", dbd, "--cache-dir", &e, "--sensors", "m_pitch", "--out", &o]);
    assert!(!r.status.success());
    assert_eq!(
        stderr(&r),
        format!(
            "error: {dbd}: the sensor list is factored out and its cache file 11d38bfd.cac is not in {e} (give the folder holding the glider's cache files)\n"
        )
    );
    assert!(!out.exists());

    // The first flight file cut 100 bytes short: read to its last whole data cycle, with one
    // warning naming it; its rows are the whole file's first rows.
    let bytes = std::fs::read(dbd).unwrap();
    let cut = temp("cut.dbd");
    std::fs::write(&cut, &bytes[..bytes.len() - 100]).unwrap();
    let cs = cut.display().to_string();
    let c = cache();
    let whole = glider(&["dbd", "export", dbd, "--cache-dir", &c, "--sensors", "m_pitch"]);
    let r = glider(&["dbd", "export", &cs, "--cache-dir", &c, "--sensors", "m_pitch"]);
    assert!(r.status.success(), "{}", stderr(&r));
    let msg = stderr(&r);
    assert!(msg.starts_with(&format!("warning: {cs}: cut at byte ")), "{msg}");
    assert!(msg.contains("whole data cycles are read"), "{msg}");
    assert_eq!(msg.lines().count(), 1);
    let (all, part) = (String::from_utf8_lossy(&whole.stdout), String::from_utf8_lossy(&r.stdout));
    assert!(part.lines().count() > 10 && part.lines().count() < all.lines().count());
    assert!(all.starts_with(&*part), "the partial file's rows are the whole file's first rows");
    let info = glider(&["dbd", "info", &cs, "--cache-dir", &c, "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&info.stdout).unwrap();
    assert!(v["files"][0]["partial"].as_str().unwrap().contains("cut at byte"));
    // A file cut inside its header cannot be read: an error, and nothing written.
    std::fs::write(&cut, &bytes[..60]).unwrap();
    let r = glider(&["dbd", "export", &cs, "--cache-dir", &c, "--sensors", "m_pitch", "--out", &o]);
    assert!(!r.status.success());
    let msg = stderr(&r);
    assert!(msg.starts_with(&format!("error: {cs}: ")), "{msg}");
    assert_eq!(msg.lines().count(), 1);
    assert!(!out.exists());
    // With --skip-bad-files the other file is read and the bad one reported.
    let r = glider(&[
        "dbd",
        "export",
        &cs,
        &f[2],
        "--cache-dir",
        &c,
        "--sensors",
        "m_pitch",
        "--skip-bad-files",
        "--out",
        &o,
    ]);
    assert!(r.status.success(), "{}", stderr(&r));
    assert!(stderr(&r).starts_with(&format!("warning: left out: {cs}: ")), "{}", stderr(&r));
    assert!(out.exists());
    let _ = std::fs::remove_file(&out);
    let _ = std::fs::remove_file(&cut);
}

/// `flight-fit --dbd` makes the log from the raw files and fits it in one step: the same fit as
/// `flight-fit --data` on the log the data's author made (gliderflight's published C_d0 0.14962
/// and m_g 70.103 kg, to the published digits).
#[test]
fn flight_fit_reads_the_raw_files_in_one_step() {
    let run = |source: Vec<String>| {
        let mut args = vec!["flight-fit".to_string()];
        args.extend(source);
        for a in "--fit cd0,mg --min-depth 10 --max-depth 35 --rho0 1004 --set ah=3.8,cd1=10.5 \
                  --initial mg=70,vg=0.0697211155,cd0=0.15 --json"
            .split_whitespace()
        {
            args.push(a.to_string());
        }
        let o = glider(&args.iter().map(String::as_str).collect::<Vec<_>>());
        assert!(o.status.success(), "{}", stderr(&o));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        (v["fitted"]["cd0"].as_f64().unwrap(), v["fitted"]["mg"].as_f64().unwrap())
    };
    let mut raw = vec!["--dbd".to_string()];
    raw.extend(files());
    raw.extend(
        ["--cache-dir", &cache(), "--pitch-scale", "0.86", "--pitch-offset", "-0.004", "--lon", "15", "--lat", "54"]
            .map(String::from),
    );
    let (cd0, mg) = run(raw);
    let csv = data().join("../../../crates/glider-flight/tests/data/comet-2016-174/comet-2016-174.csv");
    let (cd0_csv, mg_csv) = run(vec!["--data".into(), csv.display().to_string()]);
    assert_eq!((cd0, mg), (cd0_csv, mg_csv), "the raw files give the author's log bit for bit, so the same fit");
    assert!((cd0 - 0.14962).abs() <= 2e-5 && (mg - 70.103).abs() <= 7.5e-3, "C_d0 {cd0}, m_g {mg}");
    let o = glider(&["flight-fit", "--dbd", &files()[0], "--fit", "cd0"]);
    assert!(!o.status.success() && stderr(&o).contains("--dbd needs --lon and --lat"), "{}", stderr(&o));
}
