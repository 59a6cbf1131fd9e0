//! Memory does not grow with the number of rows: `glider simulate` streams its rows to the
//! file of `--out` for both models (the 6-DOF figure keeps a bounded subset of the samples).
//! The peak resident memory of the child process (`VmHWM` of `/proc/<pid>/status`, Linux,
//! read every 5 ms while it runs) stays below a bound that holding the rows would exceed
//! several times over.
use std::process::Command;
use std::time::Duration;

/// Runs `glider args` and returns its peak resident set (MiB) as last seen while it ran.
fn peak_rss_mib(args: &[String]) -> f64 {
    let mut child = Command::new(env!("CARGO_BIN_EXE_glider"))
        .args(args)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let status_file = format!("/proc/{}/status", child.id());
    let mut peak_kib = 0u64;
    loop {
        if let Ok(text) = std::fs::read_to_string(&status_file)
            && let Some(line) = text.lines().find(|l| l.starts_with("VmHWM:"))
        {
            let kib: u64 = line.split_whitespace().nth(1).and_then(|v| v.parse().ok()).unwrap_or(0);
            peak_kib = peak_kib.max(kib);
        }
        if child.try_wait().unwrap().is_some() {
            break;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    let o = child.wait_with_output().unwrap();
    assert!(o.status.success(), "{args:?}: {}", String::from_utf8_lossy(&o.stderr));
    peak_kib as f64 / 1024.0
}

#[test]
#[cfg(target_os = "linux")]
fn simulate_streams_its_rows_for_both_models() {
    let dir = std::env::temp_dir().join(format!("glider-memory-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("rows.csv");
    let svg = dir.join("path.svg");
    let rows = 600_000usize;
    for model in ["planar", "six-dof"] {
        let mut args: Vec<String> = ["simulate", "--model", model, "--duration", "6000", "--output-interval", "0.01"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        args.extend(["--out".into(), out.display().to_string()]);
        if model == "six-dof" {
            args.extend(["--rp2".into(), "0.002".into(), "--svg".into(), svg.display().to_string()]);
        }
        let peak_mib = peak_rss_mib(&args);
        let text = std::fs::read_to_string(&out).unwrap();
        let lines = text.lines().count();
        // The header and one row per output time 0, 0.01, ..., 6000.
        assert_eq!(lines, rows + 2, "{model}");
        // Holding the rows (as text and as samples) would take more than this.
        let csv_mib = text.len() as f64 / (1024.0 * 1024.0);
        drop(text);
        eprintln!("{model}: {lines} lines, {csv_mib:.0} MiB of CSV, peak RSS {peak_mib:.1} MiB");
        assert!(csv_mib > 60.0, "{model}: the run is long enough to tell ({csv_mib} MiB)");
        // The output grid (8 bytes a row) and the figure's 20,000 samples are all that grow.
        assert!(peak_mib > 0.0 && peak_mib < 40.0, "{model}: peak RSS {peak_mib:.1} MiB for {csv_mib:.0} MiB of rows");
    }
    let figure = std::fs::read_to_string(&svg).unwrap();
    assert!(figure.starts_with("<svg") && figure.trim_end().ends_with("</svg>"));
    std::fs::remove_dir_all(&dir).unwrap();
}
