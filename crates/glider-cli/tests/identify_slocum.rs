//! `glider identify --model slocum` on the comet raw files: the report, the trace, the figure,
//! the fitted vehicle file read back, and one-line errors.
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

mod common;

fn glider(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_glider")).args(args).output().expect("run glider")
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The flags that make the comet log from the raw files, with the published log's ADCP.
fn comet_args() -> Vec<String> {
    let (files, cache) = common::comet_dbd();
    let mut a: Vec<String> = ["identify", "--model", "slocum", "--dbd"].iter().map(|s| s.to_string()).collect();
    a.extend(files);
    for s in ["--cache-dir", &cache, "--lon", "15", "--lat", "54"] {
        a.push(s.into());
    }
    for s in ["--pitch-scale", "0.86", "--pitch-offset", "-0.004", "--adcp"] {
        a.push(s.into());
    }
    a.push(root().join("crates/glider-flight/tests/data/comet-2016-174/comet-2016-174.csv").display().to_string());
    a
}

fn run(extra: &[&str]) -> Output {
    let mut a = comet_args();
    a.extend(extra.iter().map(|s| s.to_string()));
    let refs: Vec<&str> = a.iter().map(String::as_str).collect();
    glider(&refs)
}

fn tmp(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!("identify-slocum-{}-{name}", std::process::id()))
}

/// The JSON report, the per-sample trace (its model pitch gives the report's rms again), the
/// figure, and the fitted vehicle file: identifying again from it stays at the estimate.
#[test]
fn comet_identification_through_the_cli() {
    let (trace, figure, params) = (tmp("trace.csv"), tmp("pitch.svg"), tmp("fit.toml"));
    let o = run(&[
        "--json",
        "--out",
        trace.to_str().unwrap(),
        "--figure",
        figure.to_str().unwrap(),
        "--out-params",
        params.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["model"], "slocum");
    assert_eq!(v["samples"], 13140);
    let names: Vec<&str> = v["estimates"].as_array().unwrap().iter().map(|e| e["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["cd0", "mg", "cm0", "cm_alpha", "battery_offset", "gm"]);
    let c = &v["pitch_comparison"];
    let (model, fixed) = (c["model_rms_deg"].as_f64().unwrap(), c["static_rms_deg"].as_f64().unwrap());
    assert!(model < 0.8 * fixed, "{model} vs {fixed}");
    assert!(v["adcp"]["rms_m_s"].as_f64().unwrap() <= 0.0283);
    assert!(v["steady_cd0"].as_f64().unwrap() > 0.14);
    // The trace: one row per sample, the model's pitch where it flies.
    let text = std::fs::read_to_string(&trace).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "time_s,pitch_observed_rad,pitch_model_rad,depth_observed_m,depth_model_m,speed_model_m_s,alpha_rad,w_model_m_s,w_water_m_s"
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 13140);
    let (mut ss, mut n) = (0.0, 0usize);
    for r in &rows {
        assert_eq!(r.len(), 9);
        if r[2].is_empty() {
            assert!(r[4..].iter().all(|c| c.is_empty()), "{r:?}");
            continue;
        }
        let (obs, m): (f64, f64) = (r[1].parse().unwrap(), r[2].parse().unwrap());
        if obs.abs() > 11f64.to_radians() {
            ss += (m - obs).powi(2);
            n += 1;
        }
    }
    assert_eq!(n as u64, c["samples"].as_u64().unwrap());
    let rms = (ss / n as f64).sqrt().to_degrees();
    assert!((rms - model).abs() < 1e-9 * model, "{rms} vs {model}");
    assert!(std::fs::read_to_string(&figure).unwrap().starts_with("<svg"));
    // From the fitted vehicle file the fit starts at its optimum.
    let again = run(&["--json", "--params", params.to_str().unwrap()]);
    assert!(again.status.success(), "{}", String::from_utf8_lossy(&again.stderr));
    let w: serde_json::Value = serde_json::from_slice(&again.stdout).unwrap();
    for (a, b) in v["estimates"].as_array().unwrap().iter().zip(w["estimates"].as_array().unwrap()) {
        let (x, y) = (a["estimate"].as_f64().unwrap(), b["estimate"].as_f64().unwrap());
        let se = a["std_error_corrected"].as_f64().unwrap();
        assert!((x - y).abs() < 1e-3 * se, "{}: {x} vs {y}", a["name"]);
    }
    for p in [trace, figure, params] {
        let _ = std::fs::remove_file(p);
    }
}

/// What cannot work is one line naming the cause.
#[test]
fn bad_requests_are_one_line_errors() {
    let published = root().join("crates/glider-flight/tests/data/comet-2016-174/comet-2016-174.csv");
    let o = glider(&["identify", "--model", "slocum", "--data", published.to_str().unwrap()]);
    assert!(!o.status.success());
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("battery_position_m") && e.lines().count() == 1, "{e}");
    let o = run(&["--estimate", "cd0,wingspan"]);
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && e.contains("wingspan"), "{e}");
    let o = run(&["--outputs", "pitch,pitch"]);
    assert!(!o.status.success() && String::from_utf8_lossy(&o.stderr).contains("twice"));
    let o = run(&["--min-depth", "30", "--max-depth", "10"]);
    assert!(!o.status.success() && String::from_utf8_lossy(&o.stderr).contains("depth window"));
    let o = glider(&["identify", "--data", "x.csv"]);
    assert!(!o.status.success() && String::from_utf8_lossy(&o.stderr).contains("--schedule"));
    // A vehicle whose battery travel the log leaves (the comet battery reaches 1.45 in).
    let comet = std::fs::read_to_string(root().join("params/slocum-comet.toml")).unwrap();
    let narrow = tmp("narrow.toml");
    std::fs::write(&narrow, comet.replace("max_m = 0.0381", "max_m = 0.0254")).unwrap();
    let o = run(&["--params", narrow.to_str().unwrap()]);
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && e.contains("battery travel") && e.contains("max_m"), "{e}");
    assert_eq!(e.lines().count(), 1, "{e}");
    let _ = std::fs::remove_file(narrow);
}

/// `--per dive`: every underwater stretch fitted on its own. A dive's estimates are those of
/// the same identification run on that dive's samples alone (the log cut to its time span),
/// and the drag, constant over the mission, spreads over the dives by about its standard error.
#[test]
fn dive_by_dive() {
    let o = run(&["--per", "dive", "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let r: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let dives = r["per_dive"]["dives"].as_array().unwrap();
    assert_eq!(dives.len() as u64, r["stretches"].as_u64().unwrap());
    assert!(dives.iter().all(|d| d["report"].is_object()), "every comet dive fits");
    // Dive 3 on its own: the rows of the raw-file log within its time span.
    let (files, cache) = common::comet_dbd();
    let log = tmp("raw.csv");
    let mut a: Vec<&str> = vec!["flight-log"];
    a.extend(files.iter().map(String::as_str));
    a.extend(["--cache-dir", &cache, "--lon", "15", "--lat", "54", "--pitch-scale", "0.86", "--pitch-offset"]);
    a.extend(["-0.004", "--out", log.to_str().unwrap()]);
    assert!(glider(&a).status.success());
    let text = std::fs::read_to_string(&log).unwrap();
    let span = dives[2]["time_s"].as_array().unwrap();
    let (t0, t1) = (span[0].as_f64().unwrap(), span[1].as_f64().unwrap());
    let mut lines = text.lines();
    let mut cut = format!("{}\n", lines.next().unwrap());
    for l in lines {
        let t: f64 = l.split(',').next().unwrap().parse().unwrap();
        if (t0..=t1).contains(&t) {
            cut.push_str(l);
            cut.push('\n');
        }
    }
    let dive3 = tmp("dive3.csv");
    std::fs::write(&dive3, cut).unwrap();
    let alone = glider(&["identify", "--model", "slocum", "--data", dive3.to_str().unwrap(), "--json"]);
    assert!(alone.status.success(), "{}", String::from_utf8_lossy(&alone.stderr));
    let alone: serde_json::Value = serde_json::from_slice(&alone.stdout).unwrap();
    assert_eq!(alone["estimates"], dives[2]["report"]["estimates"]);
    let spread = r["per_dive"]["spread"].as_array().unwrap();
    let cd0 = spread.iter().find(|s| s["name"] == "cd0").unwrap();
    let (sd, se) = (cd0["sd"].as_f64().unwrap(), cd0["std_error_corrected_rms"].as_f64().unwrap());
    assert!(sd > 0.0 && sd < 2.0 * se, "C_d0 spreads by {sd} against standard errors of {se}");
    for p in [log, dive3] {
        let _ = std::fs::remove_file(p);
    }
}
