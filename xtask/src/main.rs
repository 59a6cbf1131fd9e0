//! Project automation, run as `cargo xtask <command>` (alias in `.cargo/config.toml`).
//!
//! `reproduce-table1 [--check | --bless] [--runs N]` runs the report's study end to end and
//! writes docs/table1.md, docs/figures/ and tests/fixtures/table1.json.
use anyhow::{Context, Result, bail};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::path::{Path, PathBuf};

mod figures;
mod fixture;
mod identify;
mod plot;
mod study;
mod table;

const USAGE: &str = "usage: cargo xtask <command>

commands:
  reproduce-table1 [--check | --bless] [--runs N]
      Run the report's study (optimal design and conventional input, N seeded noisy experiments
      with each (default 10, the report's count), identification by equation error and by output
      error, the cost of each input) and write docs/table1.md, docs/figures/*.svg|png and, when
      absent, tests/fixtures/table1.json.
      --check  compare with the committed fixture and fail naming the entries that moved;
               writes nothing
      --bless  rewrite the fixture
";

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
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        None | Some("help" | "--help" | "-h") => {
            print!("{USAGE}");
            Ok(())
        }
        Some("reproduce-table1") => {
            let mut check = false;
            let mut bless = false;
            let mut runs = 10usize;
            let mut it = args[1..].iter();
            while let Some(a) = it.next() {
                match a.as_str() {
                    "--check" => check = true,
                    "--bless" => bless = true,
                    "--runs" => {
                        runs = it
                            .next()
                            .context("--runs needs a number")?
                            .parse()
                            .context("--runs N: N must be a positive integer")?;
                        if runs < 2 {
                            bail!("--runs {runs}: at least 2 runs are needed for a standard deviation");
                        }
                    }
                    "--help" | "-h" => {
                        print!("{USAGE}");
                        return Ok(());
                    }
                    other => bail!("unknown flag `{other}`\n{USAGE}"),
                }
            }
            if check && bless {
                bail!("--check and --bless exclude each other");
            }
            reproduce(check, bless, runs)
        }
        Some(other) => bail!("unknown command `{other}`\n{USAGE}"),
    }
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
        let text = std::fs::read_to_string(&fixture_path).with_context(|| {
            format!("{}: no committed fixture; run `cargo xtask reproduce-table1` and commit", fixture_path.display())
        })?;
        let old: serde_json::Value = serde_json::from_str(&text).with_context(|| fixture_path.display().to_string())?;
        if old["runs"].as_u64() != Some(runs as u64) {
            bail!("the fixture was made with {} runs, this check used {runs}", old["runs"]);
        }
        let moved = fixture::moved(&old, &fresh);
        if !moved.is_empty() {
            bail!(
                "{} entries left the fixture's tolerance:\n  {}\nreview the change, then run `cargo xtask reproduce-table1 --bless` and commit",
                moved.len(),
                moved.join("\n  ")
            );
        }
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
