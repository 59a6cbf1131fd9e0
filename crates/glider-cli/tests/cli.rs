//! End-to-end tests of the `glider` binary: outputs, one-line errors, no partial files.
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn glider(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_glider")).args(args).output().expect("run glider")
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn params() -> String {
    root().join("params/report-glider.toml").display().to_string()
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("glider-cli-test-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

fn json(out: &Output) -> serde_json::Value {
    assert!(out.status.success(), "stderr: {}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).expect("stdout is one JSON object")
}

fn fails_with(out: &Output, needles: &[&str]) {
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(err.trim_end().lines().count(), 1, "one line expected: {err}");
    for n in needles {
        assert!(err.contains(n), "`{n}` not in: {err}");
    }
}

#[test]
fn steady_json_has_the_documented_keys() {
    let v = json(&glider(&["steady", "--params", &params(), "--glide-angle-deg", "-30", "--speed", "0.4", "--json"]));
    for k in [
        "alpha_deg",
        "theta_deg",
        "speed",
        "v1",
        "v3",
        "excess_mass",
        "ballast_mass",
        "rp1",
        "pp1",
        "pp3",
        "fore_fill",
        "aft_fill",
    ] {
        assert!(v[k].is_number(), "missing {k}: {v}");
    }
    // theta = xi + alpha, and the fills add up to the ballast.
    approx::assert_relative_eq!(
        v["theta_deg"].as_f64().unwrap(),
        -30.0 + v["alpha_deg"].as_f64().unwrap(),
        epsilon = 1e-12
    );
    approx::assert_relative_eq!(
        v["fore_fill"].as_f64().unwrap() + v["aft_fill"].as_f64().unwrap(),
        v["ballast_mass"].as_f64().unwrap(),
        epsilon = 1e-12
    );
    // From the excess mass back to the same speed.
    let m0 = v["excess_mass"].as_f64().unwrap().to_string();
    let w =
        json(&glider(&["steady", "--params", &params(), "--glide-angle-deg", "-30", "--excess-mass", &m0, "--json"]));
    approx::assert_relative_eq!(w["speed"].as_f64().unwrap(), 0.4, epsilon = 1e-12);
}

#[test]
fn steady_without_ballast_section_is_the_movable_mass_glider() {
    let text = std::fs::read_to_string(params()).unwrap();
    let path = tmp("noballast.toml");
    std::fs::write(&path, text.split("[ballast]").next().unwrap()).unwrap();
    let v = json(&glider(&[
        "steady",
        "--params",
        path.to_str().unwrap(),
        "--glide-angle-deg",
        "-30",
        "--speed",
        "0.4",
        "--json",
    ]));
    assert!(v["rp1"].is_number());
    assert!(v.get("fore_fill").is_none());
    let out = tmp("never.csv");
    let o =
        glider(&["simulate", "--params", path.to_str().unwrap(), "--duration", "10", "--out", out.to_str().unwrap()]);
    fails_with(&o, &["[ballast]"]);
    assert!(!out.exists());
}

#[test]
fn infeasible_glide_names_the_minimum_angle() {
    fails_with(&glider(&["steady", "--glide-angle-deg", "-3", "--speed", "0.4"]), &["-3", "at least 6.31"]);
}

#[test]
fn simulate_writes_the_documented_csv() {
    let out = tmp("traj.csv");
    let sched = root().join("examples/pulses.csv");
    let v = json(&glider(&[
        "simulate",
        "--params",
        &params(),
        "--schedule",
        sched.to_str().unwrap(),
        "--duration",
        "250",
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]));
    let text = std::fs::read_to_string(&out).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next().unwrap(), "t,x,z,theta,omega2,v1,v3,alpha,speed,fore_fill,aft_fill");
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|x| x.parse().unwrap()).collect()).collect();
    assert_eq!(rows.len(), 2501);
    assert_eq!(v["rows"].as_u64().unwrap(), 2501);
    assert_eq!(rows[2500][0], 250.0);
    // Columns are consistent: alpha = atan2(v3, v1), speed = |v|.
    for r in &rows {
        assert!((r[7] - r[6].atan2(r[5])).abs() < 1e-12);
        assert!((r[8] - r[5].hypot(r[6])).abs() < 1e-12);
    }
    // RK4 with a small step agrees with the adaptive run to the accuracy of both.
    let out4 = tmp("traj4.csv");
    let o = glider(&[
        "simulate",
        "--schedule",
        sched.to_str().unwrap(),
        "--duration",
        "250",
        "--integrator",
        "rk4",
        "--dt",
        "0.05",
        "--out",
        out4.to_str().unwrap(),
    ]);
    assert!(o.status.success());
    let text4 = std::fs::read_to_string(&out4).unwrap();
    for (a, b) in text.lines().skip(1).zip(text4.lines().skip(1)).step_by(100) {
        let a: Vec<f64> = a.split(',').map(|x| x.parse().unwrap()).collect();
        let b: Vec<f64> = b.split(',').map(|x| x.parse().unwrap()).collect();
        for i in 3..7 {
            assert!((a[i] - b[i]).abs() < 1e-7, "column {i}: {} vs {}", a[i], b[i]);
        }
    }
}

#[test]
fn bad_schedule_is_one_line_and_writes_nothing() {
    let sched = tmp("bad.csv");
    std::fs::write(&sched, "t_start_s,fore_cmd_kg,aft_cmd_kg,max_rate_kg_per_s\n0,0.5,0.5,0.004\n30,0.5,1.4,0.004\n")
        .unwrap();
    let out = tmp("bad-out.csv");
    let o = glider(&[
        "simulate",
        "--schedule",
        sched.to_str().unwrap(),
        "--duration",
        "60",
        "--out",
        out.to_str().unwrap(),
    ]);
    fails_with(&o, &["bad.csv", "line 3", "aft_cmd_kg"]);
    assert!(!out.exists());
}

#[test]
fn bad_vehicle_file_names_the_field() {
    let text = std::fs::read_to_string(params()).unwrap().replace("pitch_inertia = 12.0", "pitch_inertia = 0.0");
    let path = tmp("bad.toml");
    std::fs::write(&path, text).unwrap();
    fails_with(
        &glider(&["steady", "--params", path.to_str().unwrap(), "--glide-angle-deg", "-30", "--speed", "0.4"]),
        &["bad.toml", "vehicle.pitch_inertia", "> 0"],
    );
}

#[test]
fn every_command_has_help() {
    for cmd in [vec!["--help"], vec!["steady", "--help"], vec!["simulate", "--help"]] {
        let o = glider(&cmd);
        assert!(o.status.success());
        assert!(String::from_utf8_lossy(&o.stdout).contains("Usage"));
    }
}

/// Output paths are checked before the work and written together: two flags naming the same
/// file, a missing folder for the second output, a folder or a pipe as output are one-line
/// errors that leave no file; a symbolic link is written through, not replaced.
#[test]
fn outputs_are_checked_first_and_written_together() {
    let (opt, same) = (tmp("o-opt.csv"), tmp("o-same.csv"));
    let missing = std::env::temp_dir().join("glider-cli-no-such-folder/c.csv");
    let o =
        glider(&["design", "--out-optimal", opt.to_str().unwrap(), "--out-conventional", missing.to_str().unwrap()]);
    fails_with(&o, &["--out-conventional", "does not exist"]);
    assert!(!opt.exists(), "the first output must not be written when the second cannot be");
    let s = same.to_str().unwrap();
    fails_with(&glider(&["design", "--out-optimal", s, "--out-conventional", s]), &["same file"]);
    assert!(!same.exists());
    let folder = tmp("o-folder");
    std::fs::create_dir_all(&folder).unwrap();
    fails_with(&glider(&["simulate", "--duration", "5", "--out", folder.to_str().unwrap()]), &["folder"]);
    #[cfg(unix)]
    {
        let (target, link) = (tmp("o-target.csv"), tmp("o-link.csv"));
        std::fs::write(&target, "old\n").unwrap();
        let _ = std::fs::remove_file(&link);
        std::os::unix::fs::symlink(&target, &link).unwrap();
        let o = glider(&["simulate", "--duration", "5", "--out", link.to_str().unwrap()]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        assert!(std::fs::symlink_metadata(&link).unwrap().file_type().is_symlink(), "the link was replaced");
        assert!(std::fs::read_to_string(&target).unwrap().starts_with("t,x,z,"), "the target was not written");
        let fifo = tmp("o-fifo");
        let _ = std::fs::remove_file(&fifo);
        if Command::new("mkfifo").arg(&fifo).status().is_ok_and(|s| s.success()) {
            fails_with(
                &glider(&["simulate", "--duration", "5", "--out", fifo.to_str().unwrap()]),
                &["not a regular file"],
            );
        }
    }
}

/// A reader that closes the pipe early ends the program quietly (exit 0, nothing on stderr).
#[test]
fn a_closed_pipe_ends_quietly() {
    use std::io::{BufRead, BufReader};
    let mut child = Command::new(env!("CARGO_BIN_EXE_glider"))
        .args(["simulate", "--duration", "2000"])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = String::new();
    BufReader::new(child.stdout.take().unwrap()).read_line(&mut first).unwrap();
    assert!(first.starts_with("t,x,z,"));
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success(), "status {:?}, stderr {}", out.status, String::from_utf8_lossy(&out.stderr));
    assert!(out.stderr.is_empty(), "{}", String::from_utf8_lossy(&out.stderr));
}

/// Negative numbers reach the range checks instead of being taken for flags.
#[test]
fn negative_values_get_range_errors() {
    fails_with(&glider(&["steady", "--glide-angle-deg", "-30", "--speed", "-0.4"]), &["speed", "-0.4", "positive"]);
    fails_with(&glider(&["simulate", "--duration", "-5"]), &["--duration", "-5"]);
    let sched = root().join("examples/pulses.csv");
    let s = sched.to_str().unwrap();
    fails_with(&glider(&["fisher", "--schedule", s, "--duration", "250", "--noise", "-1,1,1"]), &["noise", "positive"]);
}

/// The committed `tests/fixtures/fisher-pulses.json` is this command's output byte for byte
/// (the Python package's tests compare `glider_toolkit.fisher` with it where no `glider`
/// binary is at hand).
#[test]
fn fisher_json_is_the_committed_fixture() {
    let out = glider(&[
        "fisher",
        "--params",
        &params(),
        "--schedule",
        &root().join("examples/pulses.csv").display().to_string(),
        "--duration",
        "250",
        "--json",
    ]);
    assert!(out.status.success(), "stderr: {}", String::from_utf8_lossy(&out.stderr));
    let fixture = std::fs::read(root().join("tests/fixtures/fisher-pulses.json")).unwrap();
    assert!(out.stdout == fixture, "glider fisher --json differs from tests/fixtures/fisher-pulses.json");
}

#[test]
fn simulate_noise_is_seeded_and_keeps_the_clean_values() {
    let run = |seed: &str, name: &str| {
        let out = tmp(name);
        let o = glider(&[
            "simulate",
            "--schedule",
            &root().join("examples/pulses.csv").display().to_string(),
            "--duration",
            "250",
            "--noise",
            "1e-3,5e-3,5e-3",
            "--seed",
            seed,
            "--keep-clean",
            "--no-initial-row",
            "--out",
            &out.display().to_string(),
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let err = String::from_utf8_lossy(&o.stderr).to_string();
        assert!(err.starts_with(&format!("wrote {}: 2500 rows over 250 s (planar", out.display())), "{err}");
        std::fs::read_to_string(out).unwrap()
    };
    let a = run("11", "noisy-a.csv");
    assert_eq!(a, run("11", "noisy-b.csv"), "the same seed gives the same file");
    assert_ne!(a, run("12", "noisy-c.csv"));
    let mut lines = a.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header[11..], ["omega2_clean", "v1_clean", "v3_clean"]);
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
    assert_eq!(rows[0][0], 0.1, "the t = 0 row is left out");
    // The residual standard deviation of n = 2500 normals is within 5 x 1/sqrt(2n) of sigma.
    for (j, sigma) in [(4, 1e-3), (5, 5e-3), (6, 5e-3)] {
        let ss: f64 = rows.iter().map(|r| (r[j] - r[j + 7]).powi(2)).sum();
        let sd = (ss / rows.len() as f64).sqrt();
        assert!((sd / sigma - 1.0).abs() < 5.0 / (2.0 * rows.len() as f64).sqrt(), "column {}: sd {sd}", header[j]);
    }
}
