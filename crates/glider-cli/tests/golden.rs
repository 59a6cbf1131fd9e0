//! Golden tests: every user-facing command of the README's quick start (and of
//! docs/slocum.md) run as a user runs it, with its standard output, its standard error and
//! every file it writes compared byte for byte with the copies committed in `tests/golden/`
//! (one folder per command, `tests/golden/README.md`). They freeze what the tool writes, so
//! that a change of the library crates can show that it changed no output.
//!
//! Each test copies the inputs (the report's vehicle file, `examples/`, the comet log and the
//! comet binary files) into a scratch folder at their paths in the repository and runs the
//! commands there with the README's relative paths, so that the paths the outputs name (the
//! command line recorded by `flight-fit --toml-out`, the `out` of a JSON report) are the
//! same on every machine. Commands that read what an earlier one wrote (the designed
//! schedule, the simulated measurements, the fitted vehicle file) run in the README's order.
//!
//! Only the wall-clock times are masked (see [`mask`]); everything else must be exact. A
//! mismatch names the command, the file and its first differing line; every mismatch of a
//! test is reported, not only the first. Inputs are kept small where the README's would write
//! megabytes: the 6-DOF spiral runs 30 s, `dbd export` and `flight-log` read two segments.
//!
//! **Regenerating.** With the environment variable `GLIDER_BLESS=1` the tests write the
//! golden files instead of comparing (each command's folder is replaced whole):
//!
//! ```sh
//! GLIDER_BLESS=1 cargo test -p glider-cli --test golden
//! ```
//!
//! Review the change with `git diff crates/glider-cli/tests/golden` before committing it.
use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The workspace root.
fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The folder of the golden copies.
fn golden() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden")
}

/// `path` as the repository names it (relative to the workspace root), for messages.
fn shown(path: &Path) -> String {
    let base = Path::new(env!("CARGO_MANIFEST_DIR"));
    path.strip_prefix(base).map_or(path.display().to_string(), |p| format!("crates/glider-cli/{}", p.display()))
}

/// Whether the tests write the golden files (`GLIDER_BLESS=1`) instead of comparing.
fn blessing() -> bool {
    std::env::var_os("GLIDER_BLESS").is_some_and(|v| v == "1")
}

/// The comet log of `flight-fit`, at its path in the repository.
const COMET: &str = "crates/glider-flight/tests/data/comet-2016-174/comet-2016-174.csv";
/// The comet binary files (20 files, 10 segments).
const DBD: &str = "tests/data/comet-2016-174/dbd";
/// The sensor-list cache of the comet binary files.
const CACHE: &str = "tests/data/comet-2016-174/dbd/cache";

/// Masks the values that legitimately differ from one run of the same command to the next:
/// the wall-clock times of `glider design`, which prints `N candidates evaluated in 6.97 s`
/// and whose JSON report has `elapsed_s` (the whole command), `search_s` (the
/// dynamic-programming search) and `refine_s` (the gradient refinement). Each such number is
/// replaced by `<masked>` (in the JSON as the string `"<masked>"`); every other byte is kept.
fn mask(text: &str) -> String {
    const JSON_TIMES: [&str; 3] = ["\"elapsed_s\": ", "\"search_s\": ", "\"refine_s\": "];
    const EVALUATED: &str = " candidates evaluated in ";
    let mut out = String::with_capacity(text.len());
    for line in text.split_inclusive('\n') {
        let (body, end) = match line.strip_suffix('\n') {
            Some(b) => (b, "\n"),
            None => (line, ""),
        };
        if let Some(key) = JSON_TIMES.iter().find(|k| body.trim_start().starts_with(**k)) {
            let at = body.find(key).unwrap() + key.len();
            let comma = if body.ends_with(',') { "," } else { "" };
            out.push_str(&body[..at]);
            out.push_str("\"<masked>\"");
            out.push_str(comma);
        } else if let Some(at) = body.find(EVALUATED).filter(|_| body.ends_with(" s")) {
            out.push_str(&body[..at + EVALUATED.len()]);
            out.push_str("<masked> s");
        } else {
            out.push_str(body);
        }
        out.push_str(end);
    }
    out
}

/// Where two texts first differ: the line number (from 1) and both lines, or the byte offset
/// when the lines agree (a missing final newline).
fn first_difference(golden: &[u8], now: &[u8]) -> String {
    let short = |l: Option<&[u8]>| match l {
        None => "<end of file>".to_string(),
        Some(l) => {
            let s = String::from_utf8_lossy(l);
            if s.chars().count() > 300 { format!("{}...", s.chars().take(300).collect::<String>()) } else { s.into() }
        }
    };
    let (mut g, mut n) = (golden.split(|&b| b == b'\n'), now.split(|&b| b == b'\n'));
    for line in 1.. {
        let (a, b) = (g.next(), n.next());
        if a.is_none() && b.is_none() {
            break;
        }
        if a != b {
            return format!("first difference at line {line}:\n    golden: {}\n    now:    {}", short(a), short(b));
        }
    }
    let at = golden.iter().zip(now).position(|(a, b)| a != b).unwrap_or(golden.len().min(now.len()));
    format!("first difference at byte {at} ({} bytes golden, {} now)", golden.len(), now.len())
}

/// A scratch folder holding copies of the inputs at their repository paths, in which the
/// commands of one test run; the mismatches found are collected and reported together.
struct Sandbox {
    dir: PathBuf,
    failures: Vec<String>,
}

impl Sandbox {
    /// A fresh scratch folder for the test `name`, with the inputs copied into it.
    fn new(name: &str) -> Self {
        let dir = std::env::temp_dir().join(format!("glider-golden-{}-{name}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        for file in ["params/report-glider.toml", "examples/pulses.csv", "examples/guess-glider.toml", COMET] {
            let to = dir.join(file);
            fs::create_dir_all(to.parent().unwrap()).unwrap();
            fs::copy(root().join(file), &to).unwrap_or_else(|e| panic!("copy {file}: {e}"));
        }
        copy_dir(&root().join(DBD), &dir.join(DBD));
        Self { dir, failures: Vec::new() }
    }

    /// A path inside the scratch folder.
    fn path(&self, name: &str) -> PathBuf {
        self.dir.join(name)
    }

    /// Runs `glider ARGS` in the scratch folder (it must succeed), compares the command line,
    /// its masked stdout and stderr and the files it writes with `tests/golden/CASE/` (or
    /// writes them there when blessing), and returns the masked stdout. Each entry of `files`
    /// is a file the command writes:
    ///
    /// - `NAME`: kept whole as `CASE/NAME`;
    /// - `NAME#sha256`: kept as `CASE/NAME.sha256`, its byte count and SHA-256 (for a large
    ///   binary file);
    /// - `NAME=OTHER/FILE`: compared with the golden file `OTHER/FILE` of an earlier case
    ///   (the same bytes, kept once).
    fn run(&mut self, case: &str, args: &[&str], files: &[&str]) -> String {
        let name_of = |f: &str| f.split(['#', '=']).next().unwrap().to_string();
        for f in files {
            let _ = fs::remove_file(self.path(&name_of(f)));
        }
        let out = Command::new(env!("CARGO_BIN_EXE_glider"))
            .args(args)
            .current_dir(&self.dir)
            .output()
            .unwrap_or_else(|e| panic!("run glider: {e}"));
        let command = format!("glider {}", args.join(" "));
        assert!(
            out.status.success(),
            "`{command}` (golden case {case}) failed: {}\n{}",
            out.status,
            String::from_utf8_lossy(&out.stderr)
        );
        let stdout = mask(&String::from_utf8(out.stdout).expect("stdout is UTF-8"));
        let stderr = mask(&String::from_utf8(out.stderr).expect("stderr is UTF-8"));
        let dir = golden().join(case);
        // (what is compared, its golden path, whether it is kept in this case's folder)
        let mut produced: Vec<(String, Vec<u8>, PathBuf)> = vec![
            ("the command line".into(), format!("{command}\n").into_bytes(), dir.join("command")),
            ("stdout".into(), stdout.clone().into_bytes(), dir.join("stdout")),
            ("stderr".into(), stderr.into_bytes(), dir.join("stderr")),
        ];
        for f in files {
            let name = name_of(f);
            let bytes = fs::read(self.path(&name)).unwrap_or_else(|e| panic!("`{command}` did not write {name}: {e}"));
            produced.push(match f.split_once(['#', '=']) {
                None => (name.clone(), bytes, dir.join(&name)),
                Some((_, "sha256")) => {
                    let digest = format!("{} bytes, SHA-256 {}\n", bytes.len(), hex(&sha256(&bytes)));
                    (
                        format!("{name} (byte count and SHA-256)"),
                        digest.into_bytes(),
                        dir.join(format!("{name}.sha256")),
                    )
                }
                Some((_, other)) => (name.clone(), bytes, golden().join(other)),
            });
        }
        if blessing() {
            let _ = fs::remove_dir_all(&dir);
            fs::create_dir_all(&dir).unwrap();
            for (_, bytes, path) in produced.iter().filter(|(_, _, p)| p.starts_with(&dir)) {
                fs::write(path, bytes).unwrap();
            }
            return stdout;
        }
        let Ok(entries) = fs::read_dir(&dir) else {
            self.failures.push(format!("`{command}`: no golden copy in {} (run with GLIDER_BLESS=1)", shown(&dir)));
            return stdout;
        };
        let mut expected: Vec<PathBuf> = entries.map(|e| e.unwrap().path()).collect();
        for (name, bytes, path) in &produced {
            expected.retain(|p| p != path);
            match fs::read(path) {
                Ok(g) if g == *bytes => {}
                Ok(g) => self.failures.push(format!(
                    "`{command}`: {name} differs from {}: {}",
                    shown(path),
                    first_difference(&g, bytes)
                )),
                Err(_) => self.failures.push(format!("`{command}`: {name} has no golden copy {}", shown(path))),
            }
        }
        for path in expected {
            self.failures.push(format!("`{command}`: golden {} is no longer written", shown(&path)));
        }
        stdout
    }

    /// Removes the scratch folder and fails with every mismatch found.
    fn finish(self) {
        let _ = fs::remove_dir_all(&self.dir);
        assert!(self.failures.is_empty(), "{} golden mismatch(es):\n{}", self.failures.len(), self.failures.join("\n"));
    }
}

/// The SHA-256 digest of `data` (FIPS 180-4), for the large binary files kept as a digest.
fn sha256(data: &[u8]) -> [u8; 32] {
    const K: [u32; 64] = [
        0x428a2f98, 0x71374491, 0xb5c0fbcf, 0xe9b5dba5, 0x3956c25b, 0x59f111f1, 0x923f82a4, 0xab1c5ed5, 0xd807aa98,
        0x12835b01, 0x243185be, 0x550c7dc3, 0x72be5d74, 0x80deb1fe, 0x9bdc06a7, 0xc19bf174, 0xe49b69c1, 0xefbe4786,
        0x0fc19dc6, 0x240ca1cc, 0x2de92c6f, 0x4a7484aa, 0x5cb0a9dc, 0x76f988da, 0x983e5152, 0xa831c66d, 0xb00327c8,
        0xbf597fc7, 0xc6e00bf3, 0xd5a79147, 0x06ca6351, 0x14292967, 0x27b70a85, 0x2e1b2138, 0x4d2c6dfc, 0x53380d13,
        0x650a7354, 0x766a0abb, 0x81c2c92e, 0x92722c85, 0xa2bfe8a1, 0xa81a664b, 0xc24b8b70, 0xc76c51a3, 0xd192e819,
        0xd6990624, 0xf40e3585, 0x106aa070, 0x19a4c116, 0x1e376c08, 0x2748774c, 0x34b0bcb5, 0x391c0cb3, 0x4ed8aa4a,
        0x5b9cca4f, 0x682e6ff3, 0x748f82ee, 0x78a5636f, 0x84c87814, 0x8cc70208, 0x90befffa, 0xa4506ceb, 0xbef9a3f7,
        0xc67178f2,
    ];
    let mut h: [u32; 8] =
        [0x6a09e667, 0xbb67ae85, 0x3c6ef372, 0xa54ff53a, 0x510e527f, 0x9b05688c, 0x1f83d9ab, 0x5be0cd19];
    let mut message = data.to_vec();
    message.push(0x80);
    while message.len() % 64 != 56 {
        message.push(0);
    }
    message.extend_from_slice(&(data.len() as u64 * 8).to_be_bytes());
    for block in message.chunks_exact(64) {
        let mut w = [0u32; 64];
        for i in 0..16 {
            w[i] = u32::from_be_bytes(block[4 * i..4 * i + 4].try_into().unwrap());
        }
        for i in 16..64 {
            let s0 = w[i - 15].rotate_right(7) ^ w[i - 15].rotate_right(18) ^ (w[i - 15] >> 3);
            let s1 = w[i - 2].rotate_right(17) ^ w[i - 2].rotate_right(19) ^ (w[i - 2] >> 10);
            w[i] = w[i - 16].wrapping_add(s0).wrapping_add(w[i - 7]).wrapping_add(s1);
        }
        let mut v = h;
        for i in 0..64 {
            let s1 = v[4].rotate_right(6) ^ v[4].rotate_right(11) ^ v[4].rotate_right(25);
            let ch = (v[4] & v[5]) ^ (!v[4] & v[6]);
            let t1 = v[7].wrapping_add(s1).wrapping_add(ch).wrapping_add(K[i]).wrapping_add(w[i]);
            let s0 = v[0].rotate_right(2) ^ v[0].rotate_right(13) ^ v[0].rotate_right(22);
            let maj = (v[0] & v[1]) ^ (v[0] & v[2]) ^ (v[1] & v[2]);
            let t2 = s0.wrapping_add(maj);
            v = [t1.wrapping_add(t2), v[0], v[1], v[2], v[3].wrapping_add(t1), v[4], v[5], v[6]];
        }
        for (a, b) in h.iter_mut().zip(v) {
            *a = a.wrapping_add(b);
        }
    }
    let mut out = [0u8; 32];
    for (o, x) in out.chunks_exact_mut(4).zip(h) {
        o.copy_from_slice(&x.to_be_bytes());
    }
    out
}

/// Lower-case hexadecimal.
fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

/// The digest of the empty input and of "abc" (FIPS 180-4's example) are the standard ones.
#[test]
fn sha256_is_the_standard_digest() {
    assert_eq!(hex(&sha256(b"")), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
    assert_eq!(hex(&sha256(b"abc")), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

/// Copies the folder `from` to `to` with everything in it.
fn copy_dir(from: &Path, to: &Path) {
    fs::create_dir_all(to).unwrap();
    for e in fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        let p = e.path();
        if p.is_dir() {
            copy_dir(&p, &to.join(e.file_name()));
        } else {
            fs::copy(&p, to.join(e.file_name())).unwrap();
        }
    }
}

/// The comet binary files of the segments whose names contain one of `segments` (every
/// segment for `[""]`), sorted as the shell expands `*.[de]bd`.
fn dbd_files(segments: &[&str]) -> Vec<String> {
    let mut f: Vec<String> = fs::read_dir(root().join(DBD))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".dbd") || n.ends_with(".ebd"))
        .filter(|n| segments.iter().any(|s| n.contains(s)))
        .map(|n| format!("{DBD}/{n}"))
        .collect();
    f.sort();
    f
}

/// The value of `duration D s` in the text report of `glider design`.
fn design_duration(report: &str) -> String {
    let line = report.lines().find(|l| l.starts_with("duration ")).expect("a duration line");
    line["duration ".len()..].split(' ').next().unwrap().to_string()
}

/// `glider steady`, `simulate` (the CSV of the pulses run and the 6-DOF spiral), `fisher` and
/// `hull`.
#[test]
fn steady_simulate_fisher_hull() {
    let mut s = Sandbox::new("basic");
    let p = "params/report-glider.toml";
    let steady = ["steady", "--params", p, "--glide-angle-deg", "-30", "--speed", "0.4"];
    s.run("steady", &steady, &[]);
    s.run("steady-json", &[&steady[..], &["--json"]].concat(), &[]);
    s.run(
        "simulate-json",
        &[
            "simulate",
            "--params",
            p,
            "--schedule",
            "examples/pulses.csv",
            "--duration",
            "250",
            "--out",
            "traj.csv",
            "--json",
        ],
        &["traj.csv"],
    );
    let fisher = ["fisher", "--params", p, "--schedule", "examples/pulses.csv", "--duration", "250"];
    s.run("fisher", &fisher, &[]);
    s.run("fisher-json", &[&fisher[..], &["--json"]].concat(), &[]);
    // The README's spiral runs 600 s; 30 s keep the CSV small.
    s.run(
        "simulate-six-dof",
        &["simulate", "--model", "six-dof", "--rp2", "0.02", "--duration", "30", "--out", "spiral.csv"],
        &["spiral.csv"],
    );
    s.run(
        "simulate-six-dof-json",
        &["simulate", "--model", "six-dof", "--rp2", "0.02", "--duration", "30", "--out", "spiral.csv", "--json"],
        &["spiral.csv=simulate-six-dof/spiral.csv"],
    );
    s.run(
        "hull-json",
        &[
            "hull",
            "--nose-length",
            "0.042",
            "--body-length",
            "0.688",
            "--tail-length",
            "0.1",
            "--diameter",
            "0.085",
            "--nose-index",
            "3",
            "--tail-angle-deg",
            "25",
            "--speed",
            "0.5",
            "--density",
            "1005",
            "--viscosity",
            "1.33e-3",
            "--y-plus",
            "2.4",
            "--stl",
            "hull.stl",
            "--svg",
            "hull.svg",
            "--json",
        ],
        &["hull.stl#sha256", "hull.svg"],
    );
    s.finish();
}

/// The identification experiment: `glider design` of the physical problem (text and JSON,
/// both schedules), the noisy measurements of its optimal input, and `glider identify` by
/// output error and by equation error (text and JSON).
#[test]
fn design_and_identify() {
    let mut s = Sandbox::new("experiment");
    let p = "params/report-glider.toml";
    let design = ["design", "--params", p, "--out-optimal", "opt.csv", "--out-conventional", "conv.csv"];
    s.run("design", &design, &["opt.csv", "conv.csv"]);
    s.run("design-json", &[&design[..], &["--json"]].concat(), &["opt.csv", "conv.csv"]);
    s.run(
        "simulate-noise",
        &[
            "simulate",
            "--schedule",
            "opt.csv",
            "--duration",
            "240",
            "--output-interval",
            "1",
            "--noise",
            "1e-3,5e-3,5e-3",
            "--seed",
            "7",
            "--out",
            "meas.csv",
        ],
        &["meas.csv"],
    );
    for method in ["output-error", "equation-error"] {
        let identify = [
            "identify",
            "--params",
            "examples/guess-glider.toml",
            "--schedule",
            "opt.csv",
            "--data",
            "meas.csv",
            "--method",
            method,
        ];
        s.run(&format!("identify-{method}"), &identify, &[]);
        s.run(&format!("identify-{method}-json"), &[&identify[..], &["--json"]].concat(), &[]);
    }
    // Output error's other options on the same data: a subset of the K's with fixed noise
    // and the initial state estimated, and the start at the equation-error estimate.
    let base = ["identify", "--params", "examples/guess-glider.toml", "--schedule", "opt.csv", "--data", "meas.csv"];
    s.run(
        "identify-estimate-json",
        &[
            &base[..],
            &[
                "--method",
                "output-error",
                "--initial-state",
                "estimate",
                "--estimate",
                "k_d0,k_d,k_m0,k_m",
                "--noise",
                "1e-3,5e-3,5e-3",
                "--lags",
                "4",
                "--json",
            ],
        ]
        .concat(),
        &[],
    );
    s.run(
        "identify-start-equation-error-json",
        &[&base[..], &["--method", "output-error", "--start", "equation-error", "--solver", "nalgebra", "--json"]]
            .concat(),
        &[],
    );
    s.finish();
}

/// Design and identification from pitch, depth and speed: the design for those sensors, a
/// log of its input without a t = 0 row (`glider simulate --no-initial-row` with noise on
/// theta, z and speed, its z column named depth), `glider identify` from the known fills
/// (writing the fitted vehicle file) and from the known glide, and the redesign at the fit.
#[test]
fn real_data_design_and_identify() {
    let mut s = Sandbox::new("real-data");
    let sensors = ["--outputs", "theta,depth,speed", "--noise", "2e-3,0.02,0.01"];
    let design = [&["design"], &sensors[..], &["--initial-state", "trim", "--out-optimal", "opt.csv"]].concat();
    let report = s.run("real-design", &design, &["opt.csv"]);
    let duration = design_duration(&report);
    // Two flights of the input with their own noise: the log, and the second experiment of the
    // joint fit.
    for (case, seed, sim, log) in
        [("real-simulate-log", "11", "sim.csv", "log.csv"), ("real-simulate-log-2", "12", "sim2.csv", "log2.csv")]
    {
        let noise = ["--noise", "2e-3,0.02,0.01", "--noise-columns", "theta,z,speed", "--seed", seed];
        let simulate = ["simulate", "--schedule", "opt.csv", "--duration", &duration, "--output-interval", "1"];
        let args = [&simulate[..], &["--no-initial-row"], &noise[..], &["--out", sim]].concat();
        s.run(case, &args, &[sim]);
        write_log(&s.path(sim), &s.path(log));
    }
    let identify = [
        &[
            "identify",
            "--params",
            "examples/guess-glider.toml",
            "--schedule",
            "opt.csv",
            "--data",
            "log.csv",
            "--method",
            "output-error",
        ],
        &sensors[..],
    ]
    .concat();
    s.run(
        "real-identify-fills-json",
        &[
            &identify[..],
            &["--initial-state", "trim", "--initial-fills", "0.760028,0.310761", "--out-params", "fit.toml", "--json"],
        ]
        .concat(),
        &["fit.toml"],
    );
    s.run(
        "real-identify-glide-json",
        &[&identify[..], &["--glide-angle-deg", "-30", "--speed", "0.4", "--json"]].concat(),
        &[],
    );
    // Two experiments fitted jointly (two flights of the input: a depth offset each; the same
    // log twice is refused), and a known start whose attitude comes from the glide of the
    // vehicle file (with its warning).
    let twice = [&identify[..], &["--schedule", "opt.csv", "--data", "log2.csv"]].concat();
    s.run(
        "real-identify-two-json",
        &[&twice[..], &["--initial-state", "trim", "--initial-fills", "0.760028,0.310761", "--json"]].concat(),
        &[],
    );
    s.run(
        "real-identify-known-glide",
        &[&identify[..], &["--initial-state", "known", "--initial-fills", "0.760028,0.310761", "--initial-depth", "0"]]
            .concat(),
        &[],
    );
    s.run(
        "real-redesign",
        &[&["design", "--params", "fit.toml"], &sensors[..], &["--initial-state", "trim"]].concat(),
        &[],
    );
    s.finish();
}

/// The log `t,theta,depth,speed` a logger writes, from the CSV of `glider simulate`: its
/// columns t, theta, z (named depth) and speed, the numbers copied as they are.
fn write_log(sim: &Path, log: &Path) {
    let text = fs::read_to_string(sim).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let cols: Vec<usize> =
        ["t", "theta", "z", "speed"].iter().map(|n| header.iter().position(|h| h == n).unwrap()).collect();
    let mut out = String::from("t,theta,depth,speed\n");
    for l in lines {
        let cells: Vec<&str> = l.split(',').collect();
        out += &cols.iter().map(|&c| cells[c]).collect::<Vec<_>>().join(",");
        out.push('\n');
    }
    fs::write(log, out).unwrap();
}

/// The comet flight: `glider flight-fit` (JSON, the flight CSV and the calibration TOML), the
/// calibration applied by `glider flight-model`, and the per-profile fit.
#[test]
fn flight_fit_and_model() {
    let mut s = Sandbox::new("flight");
    s.run(
        "flight-fit-json",
        &[
            "flight-fit",
            "--data",
            COMET,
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
            "--json",
            "--out",
            "flight.csv",
            "--toml-out",
            "fit.toml",
        ],
        &["flight.csv", "fit.toml"],
    );
    s.run(
        "flight-model",
        &["flight-model", "--params", "fit.toml", "--data", COMET, "--out", "other-flight.csv"],
        // The calibration applied to the log it came from: the flight of flight-fit --out.
        &["other-flight.csv=flight-fit-json/flight.csv"],
    );
    s.run(
        "flight-fit-dynamic-json",
        &[
            "flight-fit",
            "--data",
            COMET,
            "--model",
            "dynamic",
            "--set",
            "ah=3.8,cd1=10.5",
            "--initial",
            "mg=70,vg=0.0697211155,cd0=0.15",
            "--json",
            "--toml-out",
            "dynamic-fit.toml",
        ],
        &["dynamic-fit.toml"],
    );
    s.run(
        "flight-fit-per-profile-json",
        &["flight-fit", "--data", COMET, "--fit", "cd0", "--per", "profile", "--set", "ah=3.8,cd1=10.5", "--json"],
        &[],
    );
    s.finish();
}

/// The comet binary files: `glider dbd info` (text and JSON) of all of them; `glider dbd
/// export` (to a file, and synchronised to stdout) and `glider flight-log` of two segments
/// (a long one and a short one: the whole mission's CSVs would be 3 MB).
#[test]
fn slocum_files() {
    let mut s = Sandbox::new("slocum");
    let (all, two) = (dbd_files(&[""]), dbd_files(&["-05-000.", "-05-003."]));
    let all: Vec<&str> = all.iter().map(String::as_str).collect();
    let two: Vec<&str> = two.iter().map(String::as_str).collect();
    fn with<'a>(cmd: &[&'a str], files: &[&'a str], rest: &[&'a str]) -> Vec<&'a str> {
        [cmd, files, &["--cache-dir", CACHE], rest].concat()
    }
    s.run("dbd-info", &with(&["dbd", "info"], &all, &[]), &[]);
    s.run("dbd-info-json", &with(&["dbd", "info"], &all, &["--json"]), &[]);
    let export = ["dbd", "export"];
    s.run(
        "dbd-export",
        &with(&export, &two, &["--sensors", "m_pitch,sci_water_pressure", "--out", "a.csv"]),
        &["a.csv"],
    );
    s.run(
        "dbd-export-sync",
        &with(&export, &two, &["--sensors", "m_pitch,m_depth", "--sync", "sci_water_pressure"]),
        &[],
    );
    let flight_log =
        ["--pitch-scale", "0.86", "--pitch-offset", "-0.004", "--lon", "15", "--lat", "54", "--out", "comet.csv"];
    s.run("flight-log", &with(&["flight-log"], &two, &flight_log), &["comet.csv"]);
    // The README's full Slocum model from all the raw files (its 2-MB trace by digest).
    let identify = ["identify", "--model", "slocum", "--dbd"];
    let rest = ["--lon", "15", "--lat", "54", "--pitch-scale", "0.86", "--pitch-offset", "-0.004", "--adcp", COMET];
    s.run(
        "identify-slocum",
        &with(&identify, &all, &[&rest[..], &["--out", "trace.csv"]].concat()),
        &["trace.csv#sha256"],
    );
    s.finish();
}
