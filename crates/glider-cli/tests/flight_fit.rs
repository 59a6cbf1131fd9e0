//! `glider flight-fit` on the shipped comet log: the documented JSON keys, the published
//! reference fit, the K form, and one-line errors for bad input.
use std::path::Path;
use std::process::{Command, Output};

mod common;
use common::comet_dbd;

fn glider(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_glider")).args(args).output().expect("run glider")
}

fn comet() -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../glider-flight/tests/data/comet-2016-174/comet-2016-174.csv")
        .display()
        .to_string()
}

#[test]
fn comet_reference_fit_through_the_cli() {
    let toml = std::env::temp_dir().join(format!("flight-fit-{}.toml", std::process::id()));
    let o = glider(&[
        "flight-fit",
        "--data",
        &comet(),
        "--fit",
        "cd0,mg",
        "--min-depth",
        "10",
        "--max-depth",
        "35",
        "--rho0",
        "1004",
        "--set",
        "ah=3.8,cd1=10.5",
        "--initial",
        "mg=70,vg=0.0697211155,cd0=0.15",
        "--toml-out",
        toml.to_str().unwrap(),
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    for k in ["fitted", "std_error", "rms_vertical_speed", "samples_used", "k_d0", "k_l", "k_d"] {
        assert!(v.get(k).is_some(), "missing {k}: {v}");
    }
    // The published reference fit (gliderflight): C_d0 0.14962, m_g 70.103 kg, rms 0.039 m/s,
    // within their rounding plus gliderflight's Nelder-Mead tolerance (xtol 1e-4 on C_d0/0.15
    // and m_g/70), as in lsq-ident's test.
    let cd0 = v["fitted"]["cd0"].as_f64().unwrap();
    assert!((cd0 - 0.14962).abs() <= 5e-6 + 1.5e-5, "cd0 {cd0}");
    assert!((v["fitted"]["mg"].as_f64().unwrap() - 70.103).abs() <= 5e-4 + 7e-3);
    assert!((v["rms_vertical_speed"].as_f64().unwrap() - 0.039).abs() <= 5e-4);
    // The K section parses as the vehicle file's [hydrodynamics].
    let text = std::fs::read_to_string(&toml).unwrap();
    assert!(text.contains("[hydrodynamics]") && text.contains("k_d0"), "{text}");
}

#[test]
fn bad_logs_are_one_line_errors() {
    let bad = std::env::temp_dir().join(format!("flight-bad-{}.csv", std::process::id()));
    std::fs::write(&bad, "time_s,pressure_bar,pitch_rad\n0,0.1,-0.2\n").unwrap();
    let o = glider(&["flight-fit", "--data", bad.to_str().unwrap(), "--fit", "cd0,mg"]);
    assert!(!o.status.success());
    let e = String::from_utf8_lossy(&o.stderr);
    assert_eq!(e.trim_end().lines().count(), 1, "{e}");
    assert!(e.contains("buoyancy_change_cc") || e.contains("density_kg_m3"), "{e}");
    let o = glider(&["flight-fit", "--data", &comet(), "--fit", "cd0,mg", "--min-depth", "500", "--max-depth", "600"]);
    assert!(!o.status.success());
}

fn temp(name: &str) -> std::path::PathBuf {
    std::env::temp_dir().join(format!("flight-{}-{name}", std::process::id()))
}

const REFERENCE: [&str; 8] =
    ["--fit", "cd0,mg", "--rho0", "1004", "--set", "ah=3.8,cd1=10.5", "--initial", "mg=70,vg=0.0697211155,cd0=0.15"];

#[test]
fn flight_along_the_mission_and_the_calibration_applied_again() {
    let (out, toml, again) = (temp("flight.csv"), temp("fit.toml"), temp("again.csv"));
    let mut args = vec!["flight-fit", "--data"];
    let data = comet();
    args.push(&data);
    args.extend(REFERENCE);
    args.extend(["--out", out.to_str().unwrap(), "--toml-out", toml.to_str().unwrap()]);
    let o = glider(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&out).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "time_s,pitch_rad,alpha_rad,speed_m_s,horizontal_speed_m_s,w_model_m_s,w_observed_m_s,w_water_m_s,in_window"
    );
    let rows: Vec<Vec<String>> = lines.map(|l| l.split(',').map(String::from).collect()).collect();
    assert_eq!(rows.len(), 13_140);
    // U against the ADCP column of the log over the window samples, from the two files alone.
    let log = std::fs::read_to_string(comet()).unwrap();
    let adcp: Vec<Option<f64>> =
        log.lines().skip(1).map(|l| l.split(',').nth(5).and_then(|c| c.parse().ok())).collect();
    let diffs: Vec<f64> = rows
        .iter()
        .zip(&adcp)
        .filter(|(r, a)| r[8] == "1" && a.is_some())
        .map(|(r, a)| r[3].parse::<f64>().unwrap() - a.unwrap())
        .collect();
    let rms = (diffs.iter().map(|d| d * d).sum::<f64>() / diffs.len() as f64).sqrt();
    // The published 0.028 m/s (rounded to 1 mm/s), and 0.0283 m/s to the 4 digits quoted.
    assert!((rms - 0.028).abs() <= 5e-4 && (rms - 0.0283).abs() <= 5e-5, "rms {rms}");
    // Every row: w_water = w_observed - w_model, horizontal speed = U cos(pitch + alpha).
    for r in rows.iter().filter(|r| !r[6].is_empty()) {
        let v: Vec<f64> = r[..8].iter().map(|c| c.parse().unwrap()).collect();
        assert!((v[7] - (v[6] - v[5])).abs() < 1e-15 && (v[4] - v[3] * (v[1] + v[2]).cos()).abs() < 1e-15);
    }
    // flight-model with the written calibration reproduces the same file.
    let o = glider(&[
        "flight-model",
        "--params",
        toml.to_str().unwrap(),
        "--data",
        &data,
        "--out",
        again.to_str().unwrap(),
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(std::fs::read_to_string(&again).unwrap(), text);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!((v["adcp"]["rms"].as_f64().unwrap() - rms).abs() < 1e-12, "{v}");
    for f in [out, toml, again] {
        let _ = std::fs::remove_file(f);
    }
}

#[test]
fn non_finite_moments_are_refused_before_any_file_is_written() {
    let toml = temp("moment.toml");
    for moment in ["NaN,1", "inf,0", "0,-inf"] {
        let o = glider(&["flight-fit", "--data", &comet(), "--moment", moment, "--toml-out", toml.to_str().unwrap()]);
        assert!(!o.status.success());
        let e = String::from_utf8_lossy(&o.stderr);
        assert!(e.contains("K_M0 and K_M must be finite numbers") && e.trim_end().lines().count() == 1, "{e}");
        assert!(!toml.exists());
    }
}

#[test]
fn per_dive_fit_of_the_comet_log() {
    let fig = temp("segments.png");
    let o = glider(&[
        "flight-fit",
        "--data",
        &comet(),
        "--fit",
        "cd0",
        "--per",
        "profile",
        "--set",
        "ah=3.8,cd1=10.5",
        "--segment-figure",
        fig.to_str().unwrap(),
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!((v["profiles"]["dives"].as_u64(), v["profiles"]["climbs"].as_u64()), (Some(18), Some(18)));
    let seg = v["per_segment"]["segments"].as_array().unwrap();
    assert_eq!((v["per_segment"]["parameter"].as_str(), seg.len()), (Some("vg"), 18));
    assert!(seg.iter().all(|s| s["std_error"].as_f64().unwrap() > 0.0 && s["samples"].as_u64().unwrap() > 300));
    assert!(std::fs::read(&fig).unwrap().starts_with(b"\x89PNG"));
    let _ = std::fs::remove_file(fig);
    // Periods of one hour: the last 8 minutes (from 4 h on) have no sample in the window.
    let o = glider(&["flight-fit", "--data", &comet(), "--per", "hours:1", "--fit", "cd0", "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let labels: Vec<&str> =
        v["per_segment"]["segments"].as_array().unwrap().iter().map(|s| s["label"].as_str().unwrap()).collect();
    assert_eq!(labels, ["hours 0-1", "hours 1-2", "hours 2-3", "hours 3-4"]);
    assert_eq!(v["warnings"][0], "segments without a sample in the depth window were not fitted: hours 4-5");
    let o = glider(&["flight-fit", "--data", &comet(), "--per", "hours:0", "--fit", "cd0"]);
    assert!(String::from_utf8_lossy(&o.stderr).contains("--per hours: 0: must be > 0 hours"));
    let o = glider(&["flight-fit", "--data", &comet(), "--per", "profile", "--fit", "cd0,vg"]);
    assert!(String::from_utf8_lossy(&o.stderr).contains("--per-param vg is fitted per segment: remove it from --fit"));
}

#[test]
fn a_log_with_a_byte_order_mark_and_repairs_is_read_and_reported() {
    let bad = temp("bom.csv");
    let text = std::fs::read_to_string(comet()).unwrap();
    let mut lines: Vec<&str> = text.lines().collect();
    // A repeated line (duplicate time) and an empty pressure cell.
    lines.insert(100, lines[99]);
    let cells: Vec<&str> = lines[200].split(',').collect();
    let emptied = format!("{},,{}", cells[0], cells[2..].join(","));
    lines[200] = &emptied;
    std::fs::write(&bad, format!("\u{feff}{}\n", lines.join("\n"))).unwrap();
    let mut args = vec!["flight-fit", "--data", bad.to_str().unwrap()];
    args.extend(REFERENCE);
    args.push("--json");
    let o = glider(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let log = &v["log"];
    assert_eq!((log["rows"].as_u64(), log["samples"].as_u64()), (Some(13_141), Some(13_139)));
    assert_eq!((log["duplicate_times"].as_u64(), log["missing_values"]["pressure_bar"].as_u64()), (Some(1), Some(1)));
    let _ = std::fs::remove_file(bad);
}

#[test]
fn a_log_at_constant_depth_is_a_one_line_error() {
    let flat = temp("flat.csv");
    let mut text = String::from("time_s,pressure_bar,pitch_rad,buoyancy_change_cc,density_kg_m3\n");
    for i in 0..500 {
        text += &format!("{i},2.0,-0.4,-200,1005\n");
    }
    std::fs::write(&flat, text).unwrap();
    let o = glider(&["flight-fit", "--data", flat.to_str().unwrap()]);
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && e.trim_end().lines().count() == 1, "{e}");
    assert!(e.contains("no vertical motion in the depth window"), "{e}");
    let _ = std::fs::remove_file(flat);
}

/// `--model dynamic`: its settings are refused without it and out of range with it, each in
/// one line naming the flag; a dynamic calibration file applied by `flight-model` to the log it
/// came from gives the flight of `flight-fit --out` byte for byte (the file carries the model).
#[test]
fn the_dynamic_model_through_the_cli() {
    let data = comet();
    for (args, expected) in [
        (vec!["--k1", "0.3"], "--k1 is a setting of the dynamic model: add --model dynamic"),
        (vec!["--dt", "0.5"], "--dt is a setting of the dynamic model: add --model dynamic"),
        (vec!["--model", "dynamic", "--dt", "0"], "dt = 0: must be in (0, 600] s"),
        (vec!["--model", "dynamic", "--k2", "-1"], "k2 = -1: must be >= 0"),
        (vec!["--model", "fast"], "--model fast: expected steady or dynamic"),
    ] {
        let mut a = vec!["flight-fit", "--data", &data];
        a.extend(args);
        let o = glider(&a);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success() && err.contains(expected) && err.trim().lines().count() == 1, "{a:?}: {err}");
    }
    let dir = std::env::temp_dir().join(format!("flight-dynamic-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (toml, fit_csv, model_csv) = (dir.join("fit.toml"), dir.join("fit.csv"), dir.join("model.csv"));
    let o = glider(&[
        "flight-fit",
        "--data",
        &data,
        "--model",
        "dynamic",
        "--dt",
        "0.5",
        "--set",
        "ah=3.8,cd1=10.5",
        "--toml-out",
        toml.to_str().unwrap(),
        "--out",
        fit_csv.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&toml).unwrap();
    assert!(text.contains("model = \"dynamic\"") && text.contains("dt_s = 0.5"), "{text}");
    let o = glider(&[
        "flight-model",
        "--params",
        toml.to_str().unwrap(),
        "--data",
        &data,
        "--out",
        model_csv.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(std::fs::read(&fit_csv).unwrap(), std::fs::read(&model_csv).unwrap());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// On the comet raw files (`--dbd`, the log made by the recipe of `glider flight-log`) the
/// forced dynamic fit agrees with gliderflight 1.2.1's DynamicCalibrate on the same log within
/// its optimiser's tolerance (Nelder-Mead, xtol 1e-2 on C_d0 / 0.15 and m_g / 65).
#[test]
fn the_dynamic_fit_of_the_raw_files_agrees_with_gliderflight() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let reference = root.join("crates/glider-flight/tests/data/comet-2016-174/reference/dynamic-reference.json");
    let r: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(reference).unwrap()).unwrap();
    let (files, cache) = comet_dbd();
    let mut args = vec!["flight-fit", "--dbd"];
    args.extend(files.iter().map(String::as_str));
    args.extend([
        "--cache-dir",
        &cache,
        "--lon",
        "15",
        "--lat",
        "54",
        "--pitch-scale",
        "0.86",
        "--pitch-offset",
        "-0.004",
        "--model",
        "dynamic",
        "--set",
        "ah=3.8,cd1=10.5",
        "--initial",
        "mg=70,vg=0.0697211155,cd0=0.15",
        "--json",
    ]);
    let o = glider(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let gf = &r["gliderflight"]["raw"];
    for (name, scale) in [("cd0", 0.15), ("mg", 65.0)] {
        let (ours, theirs) = (v["fitted"][name].as_f64().unwrap(), gf[name].as_f64().unwrap());
        assert!((ours - theirs).abs() <= 0.01 * scale, "{name}: {ours} vs gliderflight {theirs}");
    }
}

/// The static pitch relation of glidertrim, tan(pitch) = T1 V_b + T2 x_b + T3 (+ T4 p), on the
/// samples with |pitch| > 11 deg of the log `glider flight-log` makes from the comet raw files
/// (with its `battery_position_m`): the coefficients and the rms pitch misfit equal numpy's
/// `lstsq` on the same CSV (an independent solver), to 1e-9 relative.
#[test]
fn the_static_pitch_relation_of_the_comet_log() {
    let (files, cache) = comet_dbd();
    let out = std::env::temp_dir().join(format!("comet-battery-{}.csv", std::process::id()));
    let mut args = vec!["flight-log"];
    args.extend(files.iter().map(String::as_str));
    let out_s = out.display().to_string();
    args.extend(["--cache-dir", &cache, "--lon", "15", "--lat", "54", "--pitch-scale", "0.86", "--pitch-offset"]);
    args.extend(["-0.004", "--out", &out_s]);
    let o = glider(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let log = glider_flight::FlightLog::from_path(&out).unwrap();
    std::fs::remove_file(&out).unwrap();
    let x_b = log.battery_position_m.as_ref().expect("the flight files carry m_battpos");
    let v_b: Vec<f64> = log.buoyancy_change_cc.iter().map(|c| c * 1e-6).collect();
    // numpy 2.4.6: np.linalg.lstsq on the samples with |pitch| > 11 deg of the same CSV.
    for (with_p, expected, rms_deg) in [
        (false, &[1450.4824161590059, -19.156180549736153, 0.10378547117511872][..], 2.091916366391976),
        (
            true,
            &[1455.4092942906439, -18.877258445029092, 0.09384258213760255, 0.004013796800535374][..],
            2.086713709226421,
        ),
    ] {
        let f =
            glider_flight::fit_static_pitch(&log.pitch_rad, &v_b, x_b, &log.pressure_bar, 11f64.to_radians(), with_p)
                .expect("fits");
        assert_eq!(f.samples, 10_550);
        for (c, e) in f.coefficients.iter().zip(expected) {
            assert!((c - e).abs() <= 1e-9 * e.abs(), "{c} vs numpy {e}");
        }
        assert!((f.rms_rad.to_degrees() - rms_deg).abs() <= 1e-9 * rms_deg, "{}", f.rms_rad.to_degrees());
    }
}

/// `--segments-out`: the per-dive table as CSV, row for row the JSON's per-segment estimates
/// (the same numbers read back exactly), with the shared C_d0 on every row.
#[test]
fn the_per_dive_table_is_written_as_csv() {
    let out = std::env::temp_dir().join(format!("segments-{}.csv", std::process::id()));
    let o = glider(&[
        "flight-fit",
        "--data",
        &comet(),
        "--fit",
        "cd0",
        "--per",
        "profile",
        "--set",
        "ah=3.8,cd1=10.5",
        "--json",
        "--segments-out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let text = std::fs::read_to_string(&out).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next().unwrap(), "segment,start_s,end_s,samples,vg,vg_std_error,cd0,cd0_std_error,rms_w_m_s");
    let segments = v["per_segment"]["segments"].as_array().unwrap();
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), segments.len());
    assert!(rows.len() > 10);
    for (row, s) in rows.iter().zip(segments) {
        let num = |k: usize| row[k].parse::<f64>().unwrap();
        assert_eq!(row[0], s["label"].as_str().unwrap());
        assert_eq!(num(4), s["value"].as_f64().unwrap());
        assert_eq!(num(5), s["std_error"].as_f64().unwrap());
        assert_eq!(num(6), v["fitted"]["cd0"].as_f64().unwrap());
        assert_eq!(num(7), v["std_error"]["cd0"].as_f64().unwrap());
    }
    let _ = std::fs::remove_file(&out);
    let o = glider(&["flight-fit", "--data", &comet(), "--segments-out", out.to_str().unwrap()]);
    assert!(!o.status.success() && String::from_utf8_lossy(&o.stderr).contains("--segments-out needs --per"));
    assert!(!out.exists());
}

/// Reliability round 2, item 4: files given twice (`dbd export A A`, `flight-log` of 2,000
/// names repeating the 20 comet files, a file beside a copy of it) are read once, with one
/// warning per repeat naming both files; the rows are those of the files given once.
#[test]
fn files_given_twice_are_read_once_with_a_warning() {
    let (files, cache) = comet_dbd();
    let once = temp("once.csv");
    let twice = temp("twice.csv");
    let ebd = files.iter().find(|f| f.ends_with(".ebd")).unwrap().clone();
    let export = |paths: &[&str], out: &Path| {
        let mut args = vec!["dbd", "export", "--cache-dir", &cache, "--sensors", "sci_water_pressure", "--out"];
        let out = out.display().to_string();
        args.push(&out);
        args.extend(paths);
        glider(&args)
    };
    let a = export(&[&ebd], &once);
    assert!(a.status.success(), "{}", String::from_utf8_lossy(&a.stderr));
    let b = export(&[&ebd, &ebd], &twice);
    assert!(b.status.success(), "{}", String::from_utf8_lossy(&b.stderr));
    assert!(std::fs::read(&once).unwrap() == std::fs::read(&twice).unwrap(), "the rows differ");
    let warning = String::from_utf8_lossy(&b.stderr).into_owned();
    assert_eq!(warning.matches("read once").count(), 1, "{warning}");
    assert!(
        warning.contains(&format!("{ebd} repeats segment "))
            && warning.contains(&format!(" of {ebd} (the same computer and file kind): read once")),
        "{warning}"
    );
    // A copy under another name is the same segment.
    let copy = temp("copy-of.ebd");
    std::fs::copy(&ebd, &copy).unwrap();
    let c = export(&[&ebd, &copy.display().to_string()], &twice);
    assert!(c.status.success());
    assert!(std::fs::read(&once).unwrap() == std::fs::read(&twice).unwrap(), "the rows differ");
    // 2,000 names for the 20 files: the flight log of the 20.
    let log = |paths: &[String], out: &Path| {
        let out = out.display().to_string();
        let mut args: Vec<&str> =
            vec!["flight-log", "--cache-dir", &cache, "--lon", "15", "--lat", "54", "--out", &out];
        args.extend(paths.iter().map(String::as_str));
        glider(&args)
    };
    let a = log(&files, &once);
    assert!(a.status.success(), "{}", String::from_utf8_lossy(&a.stderr));
    let many: Vec<String> = (0..100).flat_map(|_| files.iter().cloned()).collect();
    assert_eq!(many.len(), 2000);
    let b = log(&many, &twice);
    assert!(b.status.success(), "{}", String::from_utf8_lossy(&b.stderr));
    assert!(std::fs::read(&once).unwrap() == std::fs::read(&twice).unwrap(), "the rows differ");
    assert_eq!(String::from_utf8_lossy(&b.stderr).matches("read once").count(), 1980);
}

/// Reliability round 2, item 4: a science file with another segment's flight file gave rows
/// with the flight sensors held across 50 minutes, and with `--skip-bad-files` a left-out
/// flight file's science samples took the flight values across the gap. CTD samples with no
/// flight cycle within 60 s are now left out and counted, and none at all is an error.
#[test]
fn science_samples_without_flight_cycles_are_left_out() {
    let (files, cache) = comet_dbd();
    let find = |name: &str| files.iter().find(|f| f.ends_with(name)).unwrap().clone();
    let out = temp("no-flight.csv").display().to_string();
    let log = |paths: &[String], extra: &[&str]| {
        let mut args: Vec<&str> =
            vec!["flight-log", "--cache-dir", &cache, "--lon", "15", "--lat", "54", "--out", &out];
        args.extend(extra);
        args.extend(paths.iter().map(String::as_str));
        glider(&args)
    };
    let o = log(&[find("05-000.ebd"), find("05-003.dbd")], &[]);
    assert!(!o.status.success());
    assert_eq!(
        String::from_utf8_lossy(&o.stderr).trim_end(),
        "error: flight log: none of the 907 CTD samples has a flight-computer cycle within 60 s: the science and \
         flight files given are of different segments (give each science file with its own flight file)"
    );
    // The first segment's flight file unreadable and left out: its science samples go with it.
    let dir = temp("skip-dir");
    std::fs::create_dir_all(&dir).unwrap();
    let broken = dir.join("comet-2016-174-05-000.dbd");
    std::fs::write(&broken, b"dbd_label: not a file\n").unwrap();
    let paths = [broken.display().to_string(), find("05-000.ebd"), find("05-001.dbd"), find("05-001.ebd")];
    let o = log(&paths, &["--skip-bad-files"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(
        stderr.contains(
            "warning: 854 CTD cycles left out: no flight-computer cycle within 60 s, so their pitch, pump and battery \
             are unknown (a science file without its segment's flight file, or a flight file left out)"
        ),
        "{stderr}"
    );
    let rows = std::fs::read_to_string(&out).unwrap().lines().count() - 1;
    let whole = log(&[find("05-001.dbd"), find("05-001.ebd")], &[]);
    assert!(whole.status.success());
    let alone = std::fs::read_to_string(&out).unwrap().lines().count() - 1;
    // What is left of the first segment is its last minute, next to the second's flight cycles.
    assert_eq!(rows, alone + 53, "{rows} vs {alone}");
}
