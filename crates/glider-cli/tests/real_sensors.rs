//! Design and identification for what a glider measures (pitch, depth, speed), end to end:
//! `glider design --outputs theta,depth,speed` finds a design whose written schedule
//! reproduces its cost in `glider fisher` with the same flags; `glider identify` recovers the
//! coefficients and the depth offset from a log without a t = 0 row, starting from a wrong
//! guess, with the initial fills known or only the initial glide, and writes the fitted
//! vehicle file; equation error refuses other outputs.
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn glider(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_glider")).args(args).output().expect("run glider")
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("glider-sensors-test-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

fn json(out: &Output) -> serde_json::Value {
    assert!(out.status.success(), "stderr: {}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).expect("one JSON object")
}

const SENSORS: [&str; 6] = ["--outputs", "theta,depth,speed", "--noise", "2e-3,0.02,0.01", "--initial-state", "trim"];

#[test]
fn design_for_pitch_depth_and_speed_is_reproduced_by_fisher() {
    let cfg = tmp("design.toml");
    std::fs::write(
        &cfg,
        "[grid]\nstages = 3\nrates_g_per_s = [4.0, 6.0]\namplitudes_kg = [0.1, 0.2]\ndurations_s = [40.0, 60.0]\n\
         [search]\nbeam_width = 4\nrefine_iterations = 2\n",
    )
    .unwrap();
    let opt = tmp("opt.csv");
    let mut args = vec!["design", "--config", cfg.to_str().unwrap(), "--out-optimal", opt.to_str().unwrap(), "--json"];
    args.extend(SENSORS);
    let d = json(&glider(&args));
    assert_eq!(d["outputs"]["names"], serde_json::json!(["theta", "depth", "speed"]));
    assert_eq!(d["parameters"].as_array().unwrap().last().unwrap(), "depth0");
    let duration = d["optimal"]["duration"].as_f64().unwrap().to_string();
    let mut args = vec!["fisher", "--schedule", opt.to_str().unwrap(), "--duration", &duration, "--json"];
    args.extend(SENSORS);
    let f = json(&glider(&args));
    let (a, b) = (f["criteria"]["a_optimal"].as_f64().unwrap(), d["optimal"]["cost"].as_f64().unwrap());
    // Same integrator, tolerances, samples, sensors and start: equal up to the last bits.
    assert!((a - b).abs() <= 1e-10 * b, "fisher {a} vs design {b}");
    assert_eq!(d["constraints_ok"], true);
    assert_eq!(f["parameters"], d["parameters"]);
    // Without --noise other outputs are an error that says what to give.
    let out = glider(&["fisher", "--schedule", opt.to_str().unwrap(), "--duration", "100", "--outputs", "theta,depth"]);
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && e.contains("--noise") && e.contains("one standard deviation per output"), "{e}");
}

/// A noise-free log of pitch, depth (offset 12.5 m) and speed from t = 1 s, as a logger writes it.
fn log() -> String {
    let sim = tmp("sim.csv");
    let schedule = root().join("examples/pulses.csv");
    let out = glider(&[
        "simulate",
        "--schedule",
        schedule.to_str().unwrap(),
        "--duration",
        "250",
        "--rtol",
        "1e-13",
        "--atol",
        "1e-15",
        "--output-interval",
        "1",
        "--out",
        sim.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = std::fs::read_to_string(&sim).unwrap();
    let mut rows = text.lines();
    let header: Vec<&str> = rows.next().unwrap().split(',').collect();
    let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
    let (t, th, z, v) = (col("t"), col("theta"), col("z"), col("speed"));
    let mut log = String::from("t,speed,theta,depth,temperature\n");
    for r in rows {
        let c: Vec<f64> = r.split(',').map(|x| x.parse().unwrap()).collect();
        if c[t] >= 1.0 {
            log += &format!("{},{},{},{},8.5\n", c[t], c[v], c[th], c[z] + 12.5);
        }
    }
    let path = tmp("log.csv");
    std::fs::write(&path, log).unwrap();
    path.display().to_string()
}

#[test]
fn identify_from_pitch_depth_and_speed_without_a_start_row() {
    let log = log();
    let guess = tmp("guess.toml");
    let base = std::fs::read_to_string(root().join("params/report-glider.toml")).unwrap();
    let text: String = base
        .lines()
        .map(|l| match l.split('=').next().unwrap().trim() {
            "k_l" => "k_l = 110.0".to_string(),
            "k_d0" => "k_d0 = 2.6".to_string(),
            "k_d" => "k_d = 35.0".to_string(),
            "k_m" => "k_m = -80.0".to_string(),
            _ => l.to_string(),
        })
        .collect::<Vec<_>>()
        .join("\n");
    std::fs::write(&guess, text).unwrap();
    let fit = tmp("fit.toml");
    let schedule = root().join("examples/pulses.csv").display().to_string();
    let common = [
        "identify",
        "--params",
        guess.to_str().unwrap(),
        "--schedule",
        &schedule,
        "--data",
        &log,
        "--method",
        "output-error",
        "--outputs",
        "theta,depth,speed",
        "--initial-fills",
        "0.7600278257207909,0.31076095432046946",
        "--json",
    ];
    let mut args = common.to_vec();
    args.extend(["--out-params", fit.to_str().unwrap()]);
    // No t = 0 row: the default start is trim.
    let d = json(&glider(&args));
    assert_eq!(d["initial_state"], "trim");
    let names: Vec<&str> = d["parameters"].as_array().unwrap().iter().map(|v| v.as_str().unwrap()).collect();
    assert_eq!(names, ["k_l0", "k_l", "k_d0", "k_d", "k_m0", "k_m", "depth0"]);
    let truth = [0.0, 132.5, 2.15, 25.0, 0.0, -100.0, 12.5];
    let est: Vec<f64> = d["estimate"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
    // Noise-free data: recovered to the identification's integration accuracy (1e-6 of
    // max(|K|, 1); its tolerance gives about 1e-8).
    for (i, (e, t)) in est.iter().zip(truth).enumerate() {
        assert!((e - t).abs() <= 1e-6 * t.abs().max(1.0), "{}: {e} vs {t}", names[i]);
    }
    assert_eq!(d["outputs"]["names"], serde_json::json!(["theta", "depth", "speed"]));
    // The written vehicle file holds the estimates and reads back.
    let written = std::fs::read_to_string(&fit).unwrap();
    let k_l: f64 =
        written.lines().find(|l| l.starts_with("k_l ")).unwrap().split('=').nth(1).unwrap().trim().parse().unwrap();
    assert!((k_l - 132.5).abs() < 1e-4, "{written}");
    // Without the fills the start is the glide of --glide-angle-deg/--speed (-30 deg, 0.4 m/s
    // by default, the truth's), its fills following the coefficients: the same estimates, and
    // the initial fills reported are the true trim's.
    let no_fills: Vec<&str> =
        common.iter().copied().filter(|a| !a.starts_with("--initial-fills") && !a.starts_with("0.76")).collect();
    let d = json(&glider(&no_fills));
    assert_eq!(d["initial_state"], "trim");
    let est: Vec<f64> = d["estimate"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
    for (i, (e, t)) in est.iter().zip(truth).enumerate() {
        assert!((e - t).abs() <= 1e-6 * t.abs().max(1.0), "glide-known trim {}: {e} vs {t}", names[i]);
    }
    let initial = &d["initial"];
    assert!((initial["fore_fill"].as_f64().unwrap() - 0.7600278257207909).abs() < 1e-7, "{d}");
    assert!((initial["aft_fill"].as_f64().unwrap() - 0.31076095432046946).abs() < 1e-7, "{d}");
    // Estimate mode: the initial state is estimated too, the coefficients come out the same.
    let mut args = common.to_vec();
    args.extend(["--initial-state", "estimate"]);
    let d = json(&glider(&args));
    let names: Vec<&str> = d["parameters"].as_array().unwrap().iter().map(|v| v.as_str().unwrap()).collect();
    assert_eq!(names[6..], ["depth0", "omega2_0", "v1_0", "v3_0", "theta_0"]);
    let est: Vec<f64> = d["estimate"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
    for (i, (e, t)) in est.iter().zip(truth).enumerate() {
        assert!((e - t).abs() <= 1e-6 * t.abs().max(1.0), "estimate {}: {e} vs {t}", names[i]);
    }
    // Equation error cannot use these outputs, and says which method can.
    let mut args = common.to_vec();
    args[8] = "equation-error";
    let out = glider(&args);
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && e.contains("--method output-error") && e.contains("theta,depth,speed"), "{e}");
}

/// Two experiments fitted jointly: the same log twice gives the same coefficients with
/// standard errors smaller by sqrt(2) (exactly: the information doubles).
#[test]
fn two_experiments_are_fitted_jointly() {
    let log = log();
    let schedule = root().join("examples/pulses.csv").display().to_string();
    let one = [
        "identify",
        "--schedule",
        &schedule,
        "--data",
        &log,
        "--method",
        "output-error",
        "--outputs",
        "theta,depth,speed",
        "--noise",
        "2e-3,0.02,0.01",
        "--initial-fills",
        "0.7600278257207909,0.31076095432046946",
        "--json",
    ];
    let a = json(&glider(&one));
    // The same file twice is refused (its samples would count twice); a copy of it is a
    // second experiment that happens to have the same samples, which makes the joint fit's
    // arithmetic checkable: every standard error falls by exactly sqrt(2).
    let mut same = one.to_vec();
    same.extend(["--schedule", &schedule, "--data", &log]);
    let refused = glider(&same);
    assert!(!refused.status.success());
    assert!(String::from_utf8_lossy(&refused.stderr).contains("experiments 1 and 2 have the same data"));
    let copy = tmp("copy-of-log.csv");
    std::fs::copy(&log, &copy).unwrap();
    let copy = copy.display().to_string();
    let mut two = one.to_vec();
    two.extend(["--schedule", &schedule, "--data", &copy]);
    let b = json(&glider(&two));
    let names: Vec<&str> = b["parameters"].as_array().unwrap().iter().map(|v| v.as_str().unwrap()).collect();
    assert_eq!(names[6..], ["depth0[1]", "depth0[2]"]);
    for i in 0..6 {
        let (sa, sb) = (a["std_error"][i].as_f64().unwrap(), b["std_error"][i].as_f64().unwrap());
        assert!((sa / sb - 2f64.sqrt()).abs() < 1e-6, "{}: {sa} vs {sb}", names[i]);
    }
    assert_eq!(b["experiments"].as_array().unwrap().len(), 2);
}
