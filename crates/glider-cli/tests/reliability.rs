//! The `glider` binary under hostile and extreme input (docs/reliability.md): each case is an
//! input that crashed, hung or printed a non-finite result, now a one-line error naming the
//! cause, or a finite and right value.
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::{Duration, Instant};

fn glider(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_glider")).args(args).output().expect("run glider")
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn file(rel: &str) -> String {
    root().join(rel).display().to_string()
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("glider-reliability-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// A failure with one error line on stderr containing every needle (warnings about the
/// settings, on lines of their own starting with `warning:`, may come before it).
fn fails_with(out: &Output, needles: &[&str]) {
    assert!(!out.status.success(), "succeeded: {}", String::from_utf8_lossy(&out.stdout));
    let all = stderr(out);
    let err: String = all.lines().filter(|l| !l.starts_with("warning:")).collect::<Vec<_>>().join("\n");
    assert_eq!(err.trim_end().lines().count(), 1, "one line expected: {all}");
    for n in needles {
        assert!(err.contains(n), "`{n}` not in: {err}");
    }
}

fn json(out: &Output) -> serde_json::Value {
    assert!(out.status.success(), "stderr: {}", stderr(out));
    serde_json::from_slice(&out.stdout).expect("one JSON object")
}

fn write(name: &str, text: &str) -> String {
    let p = tmp(name);
    std::fs::write(&p, text).unwrap();
    p.display().to_string()
}

/// Item 1: `[search] threads = 100000` is refused before any thread starts.
#[test]
fn design_thread_count_is_bounded() {
    for threads in ["100000", "9223372036854775807"] {
        let cfg = write(&format!("threads-{threads}.toml"), &format!("[search]\nthreads = {threads}\n"));
        let start = Instant::now();
        let out = glider(&["design", "--config", &cfg]);
        fails_with(&out, &[&format!("search.threads = {threads}: must be at most"), "available cores"]);
        assert!(start.elapsed() < Duration::from_secs(10));
    }
}

/// Item 3: counts that size allocations (1e9 and the largest TOML integer) are refused.
#[test]
fn design_counts_are_bounded() {
    for (key, section) in [("half_periods", "conventional"), ("beam_width", "search")] {
        for v in ["1000000000", "9223372036854775807"] {
            let cfg = write(&format!("{key}-{v}.toml"), &format!("[{section}]\n{key} = {v}\n"));
            let out = glider(&["design", "--config", &cfg]);
            fails_with(&out, &[&format!("{section}.{key} = {v}: must be 1 to 1000")]);
        }
    }
}

/// Samples at t = 1..11 s and one at t = 100000 s.
fn gapped_data() -> String {
    let mut text = String::from("t,omega2,v1,v3\n");
    for t in (1..=11).chain([100000]) {
        text.push_str(&format!("{t},0,0.3998,0.0113\n"));
    }
    write("gapped.csv", &text)
}

/// Item 2: one long gap is an error naming the windows by time, with either solver and as the
/// start of output error (it panicked in the differentiator).
#[test]
fn gapped_sampling_names_the_windows() {
    let data = gapped_data();
    let sched = file("examples/pulses.csv");
    for extra in [
        &["--method", "equation-error"][..],
        &["--method", "equation-error", "--solver", "nalgebra"],
        &["--method", "output-error", "--start", "equation-error", "--max-iterations", "1"],
    ] {
        let mut args = vec!["identify", "--schedule", &sched, "--data", &data];
        args.extend_from_slice(extra);
        fails_with(
            &glider(&args),
            &["sample times = t = 2 .. 100000 s", "cannot be fitted", "a gap of 99989 s", "--duration"],
        );
    }
}

/// Item 4: RK4 at 1e-12 s over 250 s is refused at once with the step budget.
#[test]
fn rk4_keeps_the_step_budget() {
    let start = Instant::now();
    let out = glider(&["simulate", "--integrator", "rk4", "--dt", "1e-12", "--duration", "250", "--json"]);
    fails_with(&out, &["dt = 1e-12", "more than the limit of 1000000 steps"]);
    assert!(start.elapsed() < Duration::from_secs(10));
}

/// Item 5: integer flags are range-checked (2h + 1 wrapped to 5 and gave k_l = 8200).
#[test]
fn integer_flags_are_range_checked() {
    let sched = file("examples/pulses.csv");
    for (flag, value) in [
        ("--sg-half-width", "9223372036854775810"),
        ("--sg-half-width", "1001"),
        ("--sg-degree", "7"),
        ("--max-iterations", "0"),
        ("--lags", "18446744073709551615"),
    ] {
        let out =
            glider(&["identify", "--schedule", &sched, "--data", &sched, "--method", "equation-error", flag, value]);
        assert!(!out.status.success());
        let err = stderr(&out);
        assert!(err.contains(flag) && err.contains(value), "{flag} {value}: {err}");
    }
}

/// Item 6: noise of 1e154 is refused (it printed inf bounds and JSON null); inside the range
/// the bounds scale exactly with the noise, so a large noise gives the finite, right answer.
#[test]
fn extreme_noise_is_refused_or_scaled_exactly() {
    let sched = file("examples/pulses.csv");
    let out = glider(&["fisher", "--schedule", &sched, "--duration", "250", "--noise", "1e154,1e154,1e154", "--json"]);
    fails_with(&out, &["noise = omega2 = 1e154", "must be in [1e-30, 1e30]"]);
    let data = tmp("noise-meas.csv");
    let d = data.display().to_string();
    assert!(
        glider(&["simulate", "--schedule", &sched, "--duration", "250", "--output-interval", "1", "--out", &d])
            .status
            .success()
    );
    let out = glider(&[
        "identify",
        "--schedule",
        &sched,
        "--data",
        &d,
        "--method",
        "output-error",
        "--noise",
        "1e154,1e154,1e154",
    ]);
    fails_with(&out, &["noise = omega2 = 1e154"]);
    let cfg = write("noise.toml", "[experiment]\nnoise = [1e154, 1e154, 1e154]\n");
    fails_with(&glider(&["design", "--config", &cfg]), &["experiment.noise", "1e154"]);
    // CRB(c sigma) = c CRB(sigma): the information is quadratic in 1/sigma.
    let crb = |noise: &str| -> Vec<f64> {
        let v = json(&glider(&["fisher", "--schedule", &sched, "--duration", "250", "--noise", noise, "--json"]));
        v["crb_sd"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
    };
    let (small, large) = (crb("1e-3,5e-3,5e-3"), crb("1e24,5e24,5e24"));
    for (s, l) in small.iter().zip(&large) {
        assert!((l / s / 1e27 - 1.0).abs() < 1e-9, "{l} vs {s}");
    }
}

/// Item 7: one sample of 1e300 is an error naming its time and column (exit 0 with a null
/// cost before).
#[test]
fn a_huge_sample_is_named() {
    let sched = file("examples/pulses.csv");
    let data = tmp("huge-meas.csv");
    let d = data.display().to_string();
    assert!(
        glider(&["simulate", "--schedule", &sched, "--duration", "250", "--output-interval", "1", "--out", &d])
            .status
            .success()
    );
    let text = std::fs::read_to_string(&data).unwrap();
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    // Line 102 is t = 100 s; v1 is the sixth column.
    let mut cells: Vec<String> = lines[101].split(',').map(String::from).collect();
    assert_eq!(cells[0], "100");
    cells[5] = "1e300".into();
    lines[101] = cells.join(",");
    std::fs::write(&data, lines.join("\n") + "\n").unwrap();
    for method in ["output-error", "equation-error"] {
        let out = glider(&["identify", "--schedule", &sched, "--data", &d, "--method", method]);
        fails_with(&out, &["line 102: t = 100 s", "1e300"]);
    }
}

/// Item 9: the hull's nose volume survives a huge nose index; a tiny one names the range.
#[test]
fn hull_nose_index_extremes() {
    let hull_with = |d: &str, n: &str| {
        let dims = ["--nose-length", "0.042", "--body-length", "0.688", "--tail-length", "0.1", "--diameter", d];
        let mut args = vec!["hull"];
        args.extend_from_slice(&dims);
        args.extend_from_slice(&["--nose-index", n, "--tail-angle-deg", "25", "--json"]);
        glider(&args)
    };
    let hull = |n: &str| hull_with("0.085", n);
    // The n = 2 nose is half a spheroid, (2/3) pi R^2 a: the rest of the hull is the same for
    // every index. The 3e5 nose is the cylinder limit pi R^2 a (1 + (2 ln 2 - 2) 2 / n).
    let cyl = std::f64::consts::PI * 0.0425f64.powi(2) * 0.042;
    let rest = json(&hull("2"))["volume"].as_f64().unwrap() - 2.0 / 3.0 * cyl;
    let v = json(&hull("3e5"))["volume"].as_f64().unwrap();
    let expect = rest + cyl * (1.0 + (2.0 * 2f64.ln() - 2.0) * 2.0 / 3e5);
    assert!((v / expect - 1.0).abs() < 1e-9, "{v} vs {expect}");
    fails_with(&hull("1e-5"), &["nose_index n = 1e-5: must be at least 0.01"]);
    // A bad diameter is not reported as a tail-angle problem.
    let out = hull_with("-1", "3");
    fails_with(&out, &["diameter D = -1"]);
    assert!(!stderr(&out).contains("--tail-angle-deg"), "{}", stderr(&out));
}

/// Item 11: a text input over 1 GiB is refused from its size, without reading it.
#[test]
fn oversized_inputs_are_refused_unread() {
    let p = tmp("huge.toml");
    std::fs::File::create(&p).unwrap().set_len((1 << 30) + 1).unwrap();
    let start = Instant::now();
    fails_with(
        &glider(&["steady", "--params", &p.display().to_string(), "--glide-angle-deg", "-30", "--speed", "0.4"]),
        &["larger than 1073741824 bytes (1 GiB)"],
    );
    assert!(start.elapsed() < Duration::from_secs(5));
    std::fs::remove_file(&p).unwrap();
}

/// Item 14: SIGINT and SIGTERM during a long write remove the temporary file and exit 130.
#[test]
fn signals_remove_the_temporary_file() {
    for signal in ["-INT", "-TERM"] {
        let dir = tmp(&format!("signal{signal}"));
        std::fs::create_dir_all(&dir).unwrap();
        let out = dir.join("traj.csv");
        let mut child = Command::new(env!("CARGO_BIN_EXE_glider"))
            .args(["simulate", "--duration", "90000", "--output-interval", "0.01", "--out", &out.display().to_string()])
            .spawn()
            .unwrap();
        // Wait for the temporary file to appear, then signal.
        let start = Instant::now();
        while std::fs::read_dir(&dir).unwrap().count() == 0 && start.elapsed() < Duration::from_secs(60) {
            std::thread::sleep(Duration::from_millis(20));
        }
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1, "the temporary file appears");
        let pid = child.id().to_string();
        assert!(Command::new("kill").args([signal, &pid]).status().unwrap().success());
        let status = child.wait().unwrap();
        assert_eq!(status.code(), Some(130), "{signal}");
        let left: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name()).collect();
        assert!(left.is_empty(), "{signal}: left {left:?}");
    }
}

/// Item 15: messages that named a wrong cause.
#[test]
fn messages_name_the_real_cause() {
    let sched = file("examples/pulses.csv");
    // --atol 1e-200 said "state became non-finite at t = NaN".
    fails_with(&glider(&["simulate", "--duration", "10", "--atol", "1e-200"]), &["atol = 1e-200", "at least 1e-30"]);
    // search_rtol = 1e-300 said "no feasible design".
    let cfg = write("rtol.toml", "[search]\nsearch_rtol = 1e-300\n");
    fails_with(&glider(&["design", "--config", &cfg]), &["search.search_rtol = 1e-300", "[1e-13, 1e-2)"]);
    // rate_g_per_s = 1e-300 said "information matrix singular" after the whole search.
    let cfg = write("rate.toml", "[conventional]\nrate_g_per_s = 1e-300\n");
    let start = Instant::now();
    fails_with(
        &glider(&["design", "--config", &cfg]),
        &["the conventional baseline", "rate_g_per_s = 1e-300", "singular"],
    );
    assert!(start.elapsed() < Duration::from_secs(5), "checked before the search");
    // --duration 100 on 250-s data said "the data come from another input".
    let data = tmp("short-meas.csv");
    let d = data.display().to_string();
    assert!(
        glider(&["simulate", "--schedule", &sched, "--duration", "250", "--output-interval", "1", "--out", &d])
            .status
            .success()
    );
    fails_with(
        &glider(&["identify", "--schedule", &sched, "--data", &d, "--method", "equation-error", "--duration", "100"]),
        &["--duration 100", "sample at t = 101 s is after the end of the experiment (100 s)"],
    );
    // k_l = 1e-300 said "|xi| must be at least NaN deg".
    let text = std::fs::read_to_string(file("params/report-glider.toml")).unwrap();
    let k_l = text.lines().find(|l| l.trim_start().starts_with("k_l ")).unwrap().to_string();
    let p = write("kl.toml", &text.replace(&k_l, "k_l = 1e-300"));
    fails_with(
        &glider(&["steady", "--params", &p, "--glide-angle-deg", "-30", "--speed", "0.4"]),
        &["at least 90.0000 deg"],
    );
    // Numbers print short.
    fails_with(&glider(&["simulate", "--duration=-1e-300"]), &["--duration -1e-300"]);
    // A small negative angle is a value, not an unknown argument.
    fails_with(
        &glider(&["steady", "--glide-angle-deg", "-1e-3", "--speed", "0.4"]),
        &["glide angle -0.0010 deg is infeasible"],
    );
    // Every float flag takes a negative value in the separate form (`--flag -1e-3`) and
    // reaches its own check.
    let pulses = file("examples/pulses.csv");
    for (args, want) in [
        (&["simulate", "--duration", "-1e-3"][..], "--duration -0.001"),
        (&["simulate", "--duration", "10", "--rtol", "-1e-3"][..], "rtol"),
        (&["simulate", "--duration", "10", "--output-interval", "-1"][..], "interval"),
        (&["fisher", "--schedule", &pulses, "--duration", "250", "--sample-interval", "-1"][..], "sample"),
        (&["hull", "--speed", "-0.5"][..], "speed"),
        (&["steady", "--speed", "-0.4"][..], "speed"),
    ] {
        let out = glider(args);
        let e = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success() && e.contains(want) && !e.contains("unexpected argument"), "{args:?}: {e}");
    }
    // A trailing slash names a folder.
    let out = tmp("x.csv/").display().to_string();
    fails_with(&glider(&["simulate", "--duration", "10", "--out", &out]), &["ends with a `/`"]);
    assert!(!tmp("x.csv").exists());
    // Output names of 245 to 255 bytes work (the temporary suffix is shortened).
    for len in [245, 255] {
        let name = format!("{}.csv", "a".repeat(len - 4));
        let out = tmp(&name);
        let o = glider(&["simulate", "--duration", "10", "--out", &out.display().to_string()]);
        assert!(o.status.success(), "{len}: {}", stderr(&o));
        assert!(out.exists());
    }
    // Six-dof at rP2 = 1e6 rises out of the water: a warning says so.
    let o = glider(&["simulate", "--model", "six-dof", "--rp2", "1e6", "--duration", "100", "--json"]);
    if o.status.success() {
        assert!(stderr(&o).contains("above the surface"), "{}", stderr(&o));
    }
}

/// Reliability round 2, item 1: a CSV log whose header has 70 million columns (140 MB), and
/// 1.1 GiB of NUL bytes (a sparse file), are refused by `flight-fit --data` and `flight-model
/// --data` at the limits of a log (a line of 1 MiB, a file of 1 GiB) instead of aborting in
/// the CSV reader at 2-3 GB.
#[test]
fn flight_logs_beyond_the_text_limits_are_refused() {
    let comet = file("crates/glider-flight/tests/data/comet-2016-174/comet-2016-174.csv");
    let params = tmp("round2-fit.toml").display().to_string();
    let fit = glider(&["flight-fit", "--data", &comet, "--fit", "cd0,mg", "--toml-out", &params]);
    assert!(fit.status.success(), "{}", stderr(&fit));
    let wide = tmp("round2-wide.csv");
    {
        use std::io::Write;
        let mut w = std::io::BufWriter::new(std::fs::File::create(&wide).unwrap());
        for _ in 0..70_000_000 / 1000 {
            w.write_all(&b"a,".repeat(1000)).unwrap();
        }
        w.write_all(b"\n1\n").unwrap();
    }
    let nul = tmp("round2-nul.csv");
    std::fs::File::create(&nul).unwrap().set_len((1 << 30) + (1 << 30) / 10).unwrap();
    let cases = [
        (
            &wide,
            "cannot read: the line starting at byte 0 is longer than 1048576 bytes (1 MiB), the limit of a line of a text input (is it the right file?)",
        ),
        (&nul, "cannot read: larger than 1073741824 bytes (1 GiB), the limit of a text input"),
    ];
    for (path, message) in cases {
        let data = path.display().to_string();
        let want = format!("error: {data}: {message}");
        for args in [vec!["flight-fit", "--data", &data], vec!["flight-model", "--params", &params, "--data", &data]] {
            let out = glider(&args);
            fails_with(&out, &[&want]);
        }
    }
    // Through a pipe the size is not known in advance: the line limit stops /dev/zero.
    let out = glider(&["flight-fit", "--data", "/dev/zero"]);
    fails_with(
        &out,
        &["error: /dev/zero: cannot read: the line starting at byte 0 is longer than 1048576 bytes (1 MiB)"],
    );
    std::fs::remove_file(&wide).unwrap();
    std::fs::remove_file(&nul).unwrap();
}

/// Reliability round 2, item 6: SIGINT and SIGTERM while an input is being read (a FIFO whose
/// writer sends nothing) exit with 130 like a signal during the run, not by the signal.
#[test]
fn signals_while_reading_exit_130() {
    for signal in ["-INT", "-TERM"] {
        let fifo = tmp(&format!("round2-fifo{signal}.csv"));
        let _ = std::fs::remove_file(&fifo);
        assert!(Command::new("mkfifo").arg(&fifo).status().unwrap().success());
        let mut child = Command::new(env!("CARGO_BIN_EXE_glider"))
            .args(["flight-fit", "--data", &fifo.display().to_string()])
            .stderr(std::process::Stdio::null())
            .spawn()
            .unwrap();
        // Opening the writer's end returns once the glider has opened the reader's: it is then
        // reading (its handler was installed first thing).
        let writer = std::fs::OpenOptions::new().write(true).open(&fifo).unwrap();
        let pid = child.id().to_string();
        assert!(Command::new("kill").args([signal, &pid]).status().unwrap().success());
        let status = child.wait().unwrap();
        drop(writer);
        assert_eq!(status.code(), Some(130), "{signal}: {status:?}");
        std::fs::remove_file(&fifo).unwrap();
    }
}

/// Reliability round 2, item 5: a fit's vehicle file with a bad `[std_error]` entry, given to
/// `design --prior`, was reported as a prior file's error at line 1 ("unknown field
/// `aft_position`, expected `mean` or `sd`"); it is the vehicle file's own error now.
#[test]
fn a_prior_vehicle_file_reports_its_own_error() {
    let text = std::fs::read_to_string(root().join("params/report-glider.toml")).unwrap();
    let prior = write("round2-prior.toml", &format!("{text}\n[std_error]\nk_l = -1.0\n"));
    fails_with(
        &glider(&["design", "--prior", &prior]),
        &[&format!("error: {prior}: std_error.k_l = -1: a standard error must be finite and >= 0")],
    );
}
