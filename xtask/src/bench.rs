//! `cargo xtask bench-summary`: the criterion results under `target/criterion` as one table,
//! each bench with the machine it ran on, its mean and the range of its per-sample means (the
//! spread over criterion's samples, each the mean of many iterations), so that docs/performance.md
//! quotes ranges rather than single numbers.
use anyhow::{Context, Result};
use serde::Deserialize;
use std::path::{Path, PathBuf};

#[derive(Deserialize)]
struct Benchmark {
    full_id: String,
}

#[derive(Deserialize)]
struct Sample {
    iters: Vec<f64>,
    times: Vec<f64>,
}

#[derive(Deserialize)]
struct Estimate {
    point_estimate: f64,
}

#[derive(Deserialize)]
struct Estimates {
    mean: Estimate,
}

/// Every `new/` result folder below `dir`.
fn results(dir: &Path, out: &mut Vec<PathBuf>) -> Result<()> {
    for entry in std::fs::read_dir(dir).with_context(|| dir.display().to_string())? {
        let path = entry?.path();
        if path.is_dir() {
            if path.file_name().is_some_and(|n| n == "new") && path.join("sample.json").exists() {
                out.push(path);
            } else {
                results(&path, out)?;
            }
        }
    }
    Ok(())
}

fn read<T: for<'de> Deserialize<'de>>(path: &Path) -> Result<T> {
    let text = std::fs::read_to_string(path).with_context(|| path.display().to_string())?;
    serde_json::from_str(&text).with_context(|| path.display().to_string())
}

/// A time in seconds with its unit.
fn show(s: f64) -> String {
    match s {
        s if s >= 1.0 => format!("{s:.3} s"),
        s if s >= 1e-3 => format!("{:.3} ms", s * 1e3),
        s if s >= 1e-6 => format!("{:.2} us", s * 1e6),
        s => format!("{:.1} ns", s * 1e9),
    }
}

/// The machine: CPU model and core count (from /proc/cpuinfo) and the 1-minute load average.
fn machine() -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo").unwrap_or_default();
    let model = cpu
        .lines()
        .find_map(|l| l.strip_prefix("model name"))
        .map_or("unknown CPU", |m| m.trim_start_matches([' ', '\t', ':']));
    let cores = std::thread::available_parallelism().map_or(0, |n| n.get());
    let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    let load = load.split_whitespace().next().unwrap_or("?");
    format!("{model}, {cores} cores, load average {load} (1 min) now")
}

/// Prints the table of every result under `target/criterion` whose id contains `filter`.
pub fn summary(root: &Path, filter: Option<&str>) -> Result<()> {
    let dir = root.join("target/criterion");
    let mut found = Vec::new();
    results(&dir, &mut found).with_context(|| format!("{}: run `cargo bench` first", dir.display()))?;
    let mut rows = Vec::new();
    for new in found {
        let id = read::<Benchmark>(&new.join("benchmark.json"))?.full_id;
        if filter.is_some_and(|f| !id.contains(f)) {
            continue;
        }
        let s: Sample = read(&new.join("sample.json"))?;
        let mean = read::<Estimates>(&new.join("estimates.json"))?.mean.point_estimate * 1e-9;
        let mut per: Vec<f64> = s.iters.iter().zip(&s.times).map(|(n, t)| t / n * 1e-9).collect();
        per.sort_by(f64::total_cmp);
        let (lo, hi) = (per.first().copied().unwrap_or(f64::NAN), per.last().copied().unwrap_or(f64::NAN));
        rows.push((id, mean, lo, hi, per.len()));
    }
    rows.sort_by(|a, b| a.0.cmp(&b.0));
    println!("Machine: {}", machine());
    println!("| bench | mean | range of the per-sample means | samples |");
    println!("|---|---|---|---|");
    for (id, mean, lo, hi, n) in rows {
        println!("| `{id}` | {} | {} - {} | {n} |", show(mean), show(lo), show(hi));
    }
    Ok(())
}
