//! `glider flight-fit` on the shipped comet log: the documented JSON keys, the published
//! reference fit, the K form, and one-line errors for bad input.
use std::path::Path;
use std::process::{Command, Output};

fn glider(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_glider")).args(args).output().expect("run glider")
}

fn comet() -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../lsq-ident/tests/data/comet-2016-174/comet-2016-174.csv")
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
    // The published reference fit (gliderflight): C_d0 0.14962 (0.5 %), m_g 70.103 kg
    // (0.05 kg), rms misfit 0.039 m/s (0.001 m/s).
    let cd0 = v["fitted"]["cd0"].as_f64().unwrap();
    assert!((cd0 - 0.14962).abs() <= 0.005 * 0.14962, "cd0 {cd0}");
    assert!((v["fitted"]["mg"].as_f64().unwrap() - 70.103).abs() <= 0.05);
    assert!((v["rms_vertical_speed"].as_f64().unwrap() - 0.039).abs() <= 0.001);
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
