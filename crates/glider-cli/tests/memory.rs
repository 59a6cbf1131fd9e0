//! Memory does not grow with the number of rows: `glider simulate` streams its rows to the
//! file of `--out` for both models (the 6-DOF figure keeps a bounded subset of the samples).
//! The peak resident memory of the child process (`VmHWM` of `/proc/<pid>/status`, Linux,
//! read every 5 ms while it runs) stays below a bound that holding the rows would exceed
//! several times over.
use std::process::Command;
use std::time::Duration;

/// Runs `glider args` and returns its peak resident set (MiB) as last seen while it ran.
fn peak_rss_mib(args: &[String]) -> f64 {
    let (peak, o) = peak_rss_and_output(args);
    assert!(o.status.success(), "{args:?}: {}", String::from_utf8_lossy(&o.stderr));
    peak
}

/// Runs `glider args`: its peak resident set (MiB) as last seen while it ran, and its output
/// (stderr through a file: a pipe that is not drained while the child runs would block it).
fn peak_rss_and_output(args: &[String]) -> (f64, std::process::Output) {
    use std::sync::atomic::{AtomicUsize, Ordering};
    static CALL: AtomicUsize = AtomicUsize::new(0);
    let err_path = std::env::temp_dir().join(format!(
        "glider-memory-stderr-{}-{}",
        std::process::id(),
        CALL.fetch_add(1, Ordering::Relaxed)
    ));
    let err_file = std::fs::File::create(&err_path).unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_glider"))
        .args(args)
        .stdout(std::process::Stdio::null())
        .stderr(err_file)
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
    let mut o = child.wait_with_output().unwrap();
    o.stderr = std::fs::read(&err_path).unwrap();
    std::fs::remove_file(&err_path).unwrap();
    (peak_kib as f64 / 1024.0, o)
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

/// Reliability round 2, item 3: the binary reader holds one chunk and one cycle, not the file.
/// A valid science file padded to 3 GB (a sparse file) read at 3.15 GB resident and ignored the
/// padding without a word; now it reads in a few MiB and says how many bytes follow the end tag.
/// A `.ebd` name linked to `/dev/zero` read until the allocator failed; now it is refused after
/// the 8 MiB a header and sensor list may take. 2,000 names repeating the 20 comet files are
/// read in the memory of the 20.
#[test]
#[cfg(target_os = "linux")]
fn binary_files_are_read_in_bounded_memory() {
    let dir = std::env::temp_dir().join(format!("glider-memory-dbd-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let dbd = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/comet-2016-174/dbd");
    let cache = dbd.join("cache").display().to_string();
    let ebd = dbd.join("comet-2016-174-05-000.ebd");
    let padded = dir.join("padded.ebd");
    std::fs::copy(&ebd, &padded).unwrap();
    let len = std::fs::metadata(&ebd).unwrap().len();
    std::fs::OpenOptions::new().write(true).open(&padded).unwrap().set_len(3 << 30).unwrap();
    let args = |rest: &[&str]| -> Vec<String> { rest.iter().map(|s| s.to_string()).collect() };
    let (peak, o) = peak_rss_and_output(&args(&["dbd", "info", &padded.display().to_string(), "--cache-dir", &cache]));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let warning = String::from_utf8_lossy(&o.stderr).into_owned();
    let after = (3u64 << 30) - len;
    assert!(
        warning.contains(&format!("padded.ebd: {after} bytes follow its end tag `X` at byte {} ", len - 1)),
        "{warning}"
    );
    assert!(peak < 64.0, "3 GB file read at {peak:.1} MiB");
    let zero = dir.join("zero.ebd");
    let _ = std::fs::remove_file(&zero);
    std::os::unix::fs::symlink("/dev/zero", &zero).unwrap();
    let (peak, o) = peak_rss_and_output(&args(&["dbd", "info", &zero.display().to_string()]));
    assert!(!o.status.success());
    assert_eq!(
        String::from_utf8_lossy(&o.stderr).trim_end(),
        format!(
            "error: {}: corrupt at byte 0: the header, sensor list and known-bytes cycle do not end within the first \
             8 MiB: this is not a Slocum binary file",
            zero.display()
        )
    );
    assert!(peak < 64.0, "/dev/zero read at {peak:.1} MiB");
    let mut files: Vec<String> = std::fs::read_dir(&dbd)
        .unwrap()
        .map(|e| e.unwrap().path().display().to_string())
        .filter(|p| p.ends_with(".dbd") || p.ends_with(".ebd"))
        .collect();
    files.sort();
    assert_eq!(files.len(), 20);
    let out = dir.join("log.csv").display().to_string();
    let mut list = args(&["flight-log", "--cache-dir", &cache, "--lon", "15", "--lat", "54", "--out", &out]);
    let once = peak_rss_mib(&[list.clone(), files.clone()].concat());
    list.extend((0..100).flat_map(|_| files.iter().cloned()));
    let many = peak_rss_mib(&list);
    assert!(many < once + 16.0, "2,000 names: {many:.1} MiB, the 20 files: {once:.1} MiB");
    std::fs::remove_dir_all(&dir).unwrap();
}
