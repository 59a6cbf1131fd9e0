//! `glider identify` end to end: data simulated by `glider simulate` (its CSV is a valid
//! meas.csv), identified by both methods from a wrong starting guess.
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn glider(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_glider")).args(args).output().expect("run glider")
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A path in a directory of its own per call site and thread (the tests run in parallel and
/// each writes its own measurements and guess).
fn tmp(name: &str) -> PathBuf {
    let thread = format!("{:?}", std::thread::current().id()).replace(|c: char| !c.is_ascii_alphanumeric(), "");
    let d = std::env::temp_dir().join(format!("glider-identify-test-{}-{thread}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

fn json(out: &Output) -> serde_json::Value {
    assert!(out.status.success(), "stderr: {}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).expect("stdout is one JSON object")
}

const TRUTH: [f64; 6] = [0.0, 132.5, 2.15, 25.0, 0.0, -100.0];

/// Simulates the report's 250-s experiment at rtol 1e-13 (much tighter than identification's
/// 1e-10), every 0.1 s, and writes a vehicle file whose [hydrodynamics] is 10 % off.
fn setup() -> (String, String, String, String) {
    let params = root().join("params/report-glider.toml").display().to_string();
    let schedule = root().join("examples/pulses.csv").display().to_string();
    let meas = tmp("meas.csv").display().to_string();
    let out = glider(&[
        "simulate",
        "--params",
        &params,
        "--schedule",
        &schedule,
        "--duration",
        "250",
        "--rtol",
        "1e-13",
        "--atol",
        "1e-15",
        "--out",
        &meas,
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = std::fs::read_to_string(&params).unwrap();
    let guess = text
        .replace("k_l0 = 0.0", "k_l0 = 0.3")
        .replace("k_l = 132.5", "k_l = 145.0")
        .replace("k_d0 = 2.15", "k_d0 = 2.0")
        .replace("k_d = 25.0", "k_d = 28.0")
        .replace("k_m0 = 0.0", "k_m0 = -0.2")
        .replace("k_m = -100.0", "k_m = -90.0");
    assert_ne!(guess, text);
    let guess_path = tmp("guess.toml");
    std::fs::write(&guess_path, guess).unwrap();
    (guess_path.display().to_string(), schedule, meas, params)
}

fn estimate(v: &serde_json::Value) -> Vec<f64> {
    v["estimate"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
}

#[test]
fn identify_recovers_simulated_coefficients_with_both_methods() {
    let (guess, schedule, meas, _) = setup();
    for (method, tol) in [
        // Output error: the acceptance bound 1e-8 relative (scaled by max(|K|, 1)).
        ("output-error", 1e-8),
        // Equation error: the differentiator's accuracy at 0.1-s samples (lsq-ident's
        // noiseless test bounds it by 1e-4).
        ("equation-error", 1e-4),
    ] {
        let v = json(&glider(&[
            "identify",
            "--params",
            &guess,
            "--schedule",
            &schedule,
            "--data",
            &meas,
            "--method",
            method,
            "--json",
        ]));
        for k in ["parameters", "estimate", "std_error", "std_error_corrected", "residual_rms", "noise_sd"] {
            assert!(v[k].is_array(), "{method}: missing {k}: {v}");
        }
        for k in ["iterations", "samples"] {
            assert!(v[k].is_u64(), "{method}: missing {k}");
        }
        assert_eq!(v["method"], method);
        assert_eq!(v["converged"], true);
        assert_eq!(v["samples"], 2500);
        let names: Vec<&str> = v["parameters"].as_array().unwrap().iter().map(|x| x.as_str().unwrap()).collect();
        assert_eq!(names, ["k_l0", "k_l", "k_d0", "k_d", "k_m0", "k_m"]);
        for (x, k) in estimate(&v).iter().zip(TRUTH) {
            assert!((x - k).abs() / k.abs().max(1.0) < tol, "{method}: {x} vs {k}");
        }
        assert_eq!(v["initial"]["source"], "data row at t = 0");
    }
}

#[test]
fn identify_without_an_initial_row_uses_the_flags_or_the_steady_glide() {
    let (_, schedule, meas, params) = setup();
    // Keep only t,omega2,v1,v3 and drop the t = 0 row.
    let text = std::fs::read_to_string(&meas).unwrap();
    let mut short = String::from("t,omega2,v1,v3\n");
    for line in text.lines().skip(2) {
        let c: Vec<&str> = line.split(',').collect();
        short.push_str(&format!("{},{},{},{}\n", c[0], c[4], c[5], c[6]));
    }
    let bare = tmp("bare.csv").display().to_string();
    std::fs::write(&bare, short).unwrap();
    // The vehicle file has the true coefficients, so its steady glide is the simulated start.
    let v = json(&glider(&[
        "identify",
        "--params",
        &params,
        "--schedule",
        &schedule,
        "--data",
        &bare,
        "--method",
        "output-error",
        "--json",
    ]));
    assert!(v["initial"]["source"].as_str().unwrap().starts_with("steady glide"));
    for (x, k) in estimate(&v).iter().zip(TRUTH) {
        assert!((x - k).abs() / k.abs().max(1.0) < 1e-8, "{x} vs {k}");
    }
    // Flags that give the same state.
    let first: Vec<f64> = text.lines().nth(1).unwrap().split(',').map(|s| s.parse().unwrap()).collect();
    let (theta_deg, fills) = (first[3].to_degrees().to_string(), format!("{},{}", first[9], first[10]));
    let v = json(&glider(&[
        "identify",
        "--params",
        &params,
        "--schedule",
        &schedule,
        "--data",
        &bare,
        "--method",
        "equation-error",
        "--initial-theta-deg",
        &theta_deg,
        "--initial-fills",
        &fills,
        "--json",
    ]));
    assert!(v["initial"]["source"].as_str().unwrap().starts_with("flags"));
    assert!((v["initial"]["theta"].as_f64().unwrap() - first[3]).abs() < 1e-12);
}

#[test]
fn bad_data_is_one_line_naming_the_line() {
    let (_, schedule, meas, params) = setup();
    let text = std::fs::read_to_string(&meas).unwrap();
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    // File line 8 (index 7): v1 (column 5) becomes NaN.
    let mut cells: Vec<String> = lines[7].split(',').map(String::from).collect();
    cells[5] = "NaN".into();
    lines[7] = cells.join(",");
    let bad = tmp("bad.csv").display().to_string();
    std::fs::write(&bad, lines.join("\n")).unwrap();
    // With --duration 100 the sample at t = 100.1 s (file line 1003) is after the end.
    for (data, duration, needle) in [(bad.as_str(), None, "line 8"), (meas.as_str(), Some("100"), "line 1003")] {
        let mut args = vec!["identify", "--params", &params, "--schedule", &schedule, "--data", data];
        args.extend(["--method", "equation-error"]);
        if let Some(d) = duration {
            args.extend(["--duration", d]);
        }
        let out = glider(&args);
        assert!(!out.status.success());
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        assert!(err.contains(data) && err.contains(needle), "{err}");
    }
}

/// Data that do not belong to the run are errors, not silent fits: a --duration past the end
/// of the data, a schedule other than the one whose fills the data carry, and flags that
/// contradict the data's t = 0 row.
#[test]
fn data_that_do_not_fit_the_run_are_errors() {
    let (guess, schedule, meas, _) = setup();
    let one_line = |o: &Output, needles: &[&str]| {
        assert!(!o.status.success());
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        for n in needles {
            assert!(err.contains(n), "`{n}` not in {err}");
        }
    };
    let text = std::fs::read_to_string(&meas).unwrap();
    let short = tmp("short.csv");
    std::fs::write(&short, text.lines().take(1002).collect::<Vec<_>>().join("\n") + "\n").unwrap();
    let s = short.to_str().unwrap();
    let base = ["identify", "--params", &guess, "--method", "equation-error"];
    let run = |extra: &[&str]| glider(&[&base[..], extra].concat());
    one_line(&run(&["--schedule", &schedule, "--data", s, "--duration", "250"]), &["--duration 250", "100 s"]);
    let other = tmp("other.csv");
    std::fs::write(&other, "t_start_s,fore_cmd_kg,aft_cmd_kg,max_rate_kg_per_s\n0,0.5,0.5,0.004\n").unwrap();
    one_line(&run(&["--schedule", other.to_str().unwrap(), "--data", &meas]), &["line ", "another input"]);
    one_line(
        &run(&["--schedule", &schedule, "--data", &meas, "--initial-fills", "0.5,0.5"]),
        &["--initial-fills", "t = 0 row"],
    );
}

/// Reliability round 2, item 4: `--data m.csv --data m.csv` (and a link to m.csv) fitted the
/// same samples twice and understated the standard errors by sqrt(2); it is refused, naming
/// both experiments.
#[test]
fn the_same_data_in_two_experiments_is_refused() {
    let (guess, schedule, meas, _) = setup();
    let link = tmp("meas-link.csv");
    let _ = std::fs::remove_file(&link);
    std::os::unix::fs::symlink(&meas, &link).unwrap();
    let link = link.display().to_string();
    for second in [&meas, &link] {
        let out = glider(&[
            "identify",
            "--params",
            &guess,
            "--schedule",
            &schedule,
            "--data",
            &meas,
            "--schedule",
            &schedule,
            "--data",
            second,
            "--method",
            "equation-error",
        ]);
        assert!(!out.status.success());
        let e = String::from_utf8_lossy(&out.stderr);
        assert_eq!(
            e.trim_end(),
            format!(
                "error: experiments 1 and 2 have the same data ({meas} and {second} are one file): its samples would \
                 be fitted twice and the standard errors understated; give each measurement file once"
            )
        );
    }
}
