//! Project automation, run as `cargo xtask <command>` (alias in `.cargo/config.toml`).
//!
//! `reproduce-table1 [--check | --bless] [--runs N]` runs the report's study end to end and
//! writes docs/table1.md, docs/figures/ and tests/fixtures/table1.json; `bench-summary
//! [FILTER]` tabulates the criterion results of `cargo bench` (docs/performance.md).
use anyhow::{Context, Result, bail};
use clap::{Parser, Subcommand};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::path::{Path, PathBuf};

mod bench;
mod deployment;
mod figures;
mod fixture;
mod identify;
mod input;
mod plot;
mod study;
mod summary;
mod table;

/// Project automation for the glider workspace.
#[derive(Debug, Parser)]
#[command(name = "xtask", bin_name = "cargo xtask", about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Run the report's study (optimal design and conventional input, N seeded noisy
    /// experiments with each, identification by equation error and by output error, the cost of
    /// each input) and write docs/table1.md, docs/figures/*.svg|png and, when absent,
    /// tests/fixtures/table1.json.
    #[command(name = "reproduce-table1")]
    ReproduceTable1 {
        /// Compare with the committed fixture and fail naming the entries that moved; writes nothing.
        #[arg(long, conflicts_with = "bless")]
        check: bool,
        /// Rewrite the fixture.
        #[arg(long)]
        bless: bool,
        /// Experiments per input (the report's count is 10).
        #[arg(long, value_name = "N", default_value_t = 10, value_parser = clap::value_parser!(u64).range(2..=10_000))]
        runs: u64,
    },
    /// Print the criterion results under target/criterion (after `cargo bench`) as a markdown
    /// table: each bench's mean and the range of its per-sample means, with the machine (CPU,
    /// cores, load).
    #[command(name = "bench-summary")]
    BenchSummary {
        /// Only the benches whose id contains this text.
        filter: Option<String>,
    },
    /// Write a long Slocum deployment for the whole-deployment benchmark: COPIES copies of the
    /// comet files (20 each), one after the other in time, with their cache folder.
    #[command(name = "make-deployment")]
    MakeDeployment {
        /// Copies of the 4.1-hour comet mission.
        #[arg(long, value_name = "N", default_value_t = 20, value_parser = clap::value_parser!(u64).range(1..=10_000))]
        copies: u64,
        /// Folder to write (created).
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
    },
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("xtask lives in the workspace").to_path_buf()
}

/// Names the phase the study is in: on the progress bar when stderr is a terminal, else as a
/// plain line on stderr (a CI log or a pipe shows no bar).
pub(crate) fn phase(bar: &ProgressBar, started: std::time::Instant, name: &'static str) {
    use std::io::IsTerminal as _;
    bar.set_message(name);
    if !std::io::stderr().is_terminal() {
        eprintln!("reproduce-table1: {name} ({:.1} s)", started.elapsed().as_secs_f64());
    }
}

fn main() {
    if let Err(e) = run() {
        eprintln!("error: {e:#}");
        std::process::exit(1);
    }
}

fn write(path: &Path, text: &str) -> Result<()> {
    if let Some(d) = path.parent() {
        std::fs::create_dir_all(d)?;
    }
    let tmp = path.with_extension("tmp");
    std::fs::write(&tmp, text).with_context(|| tmp.display().to_string())?;
    std::fs::rename(&tmp, path).with_context(|| path.display().to_string())
}

fn run() -> Result<()> {
    match Cli::parse().command {
        Command::ReproduceTable1 { check, bless, runs } => reproduce(check, bless, runs as usize),
        Command::BenchSummary { filter } => bench::summary(&root(), filter.as_deref()),
        Command::MakeDeployment { copies, out } => deployment::make(&root(), copies as usize, &out),
    }
}

/// Compares the fixture `fresh` of a study of `runs` experiments per input with the committed
/// one at `fixture_path` ([`fixture::moved`]): an error naming every entry that moved.
fn check_fixture(fixture_path: &Path, fresh: &serde_json::Value, runs: usize) -> Result<()> {
    let text = std::fs::read_to_string(fixture_path).with_context(|| {
        format!("{}: no committed fixture; run `cargo xtask reproduce-table1` and commit", fixture_path.display())
    })?;
    let old: serde_json::Value = serde_json::from_str(&text).with_context(|| fixture_path.display().to_string())?;
    if old["runs"].as_u64() != Some(runs as u64) {
        bail!("the fixture was made with {} runs, this check used {runs}", old["runs"]);
    }
    let moved = fixture::moved(&old, fresh);
    if !moved.is_empty() {
        bail!(
            "{} entries left the fixture's tolerance:\n  {}\nreview the change, then run `cargo xtask reproduce-table1 --bless` and commit",
            moved.len(),
            moved.join("\n  ")
        );
    }
    Ok(())
}

fn reproduce(check: bool, bless: bool, runs: usize) -> Result<()> {
    let root = root();
    let bar = ProgressBar::with_draw_target(Some(100), ProgressDrawTarget::stderr());
    bar.set_style(
        ProgressStyle::with_template("{msg:>28} [{bar:40}] {percent:>3}% {elapsed}")
            .expect("template")
            .progress_chars("=> "),
    );
    let started = std::time::Instant::now();
    let study = study::Study::run(runs, &bar, started)?;
    let fixture_path = root.join("tests/fixtures/table1.json");
    let fresh = study.fixture();
    if check {
        bar.finish_and_clear();
        check_fixture(&fixture_path, &fresh, runs)?;
        println!("table 1 matches tests/fixtures/table1.json ({} s)", started.elapsed().as_secs());
        return Ok(());
    }
    phase(&bar, started, "figures");
    let figs = figures::write_all(
        &root.join("docs/figures"),
        &study.designs.optimal,
        &study.designs.conventional,
        &study.names,
    )?;
    write(&root.join("docs/table1.md"), &table::render(&study, &figs))?;
    bar.finish_and_clear();
    let exists = fixture_path.exists();
    if bless || !exists {
        write(&fixture_path, &(serde_json::to_string_pretty(&fresh)? + "\n"))?;
        println!("wrote tests/fixtures/table1.json");
    } else {
        let old: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&fixture_path)?)?;
        let moved = fixture::moved(&old, &fresh);
        if !moved.is_empty() {
            eprintln!(
                "warning: {} entries differ from tests/fixtures/table1.json (run with --bless to accept):\n  {}",
                moved.len(),
                moved.join("\n  ")
            );
        }
    }
    println!(
        "wrote docs/table1.md and {} figures in docs/figures ({:.1} s); cost ratio optimal/conventional {:.4}",
        figs.len(),
        started.elapsed().as_secs_f64(),
        study.designs.optimal.cost / study.designs.conventional.cost
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    /// `cargo xtask reproduce-table1 --check` as a test, so that `cargo test --workspace` runs
    /// it: the report's study with 10 experiments per input against the committed fixture, at
    /// the tolerance of `fixture.rs` (about 10 s in the dev profile).
    #[test]
    fn table1_matches_the_committed_fixture() {
        let study = crate::study::Study::run(10, &indicatif::ProgressBar::hidden(), std::time::Instant::now()).unwrap();
        let path = crate::root().join("tests/fixtures/table1.json");
        if let Err(e) = crate::check_fixture(&path, &study.fixture(), 10) {
            panic!("{e:#}");
        }
    }
}
