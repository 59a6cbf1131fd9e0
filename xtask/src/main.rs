//! Project automation, run as `cargo xtask <command>` (alias in `.cargo/config.toml`).
//!
//! Commands:
//! * `reproduce-table1 [--check | --bless] [--runs N]`: regenerates the report's Table 1 study
//!   (docs/table1.md, tests/fixtures/table1.json, docs/figures/).
use anyhow::{Result, bail};

const USAGE: &str = "usage: cargo xtask <command>

commands:
  reproduce-table1 [--check | --bless] [--runs N]
      Regenerate the report's Table 1 comparison (optimal vs conventional input) into
      docs/table1.md, tests/fixtures/table1.json and docs/figures/.
";

fn main() {
    if let Err(e) = run() {
        eprintln!("error: {e}");
        std::process::exit(1);
    }
}

fn run() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        None | Some("help" | "--help" | "-h") => {
            print!("{USAGE}");
            Ok(())
        }
        Some("reproduce-table1") => bail!(
            "reproduce-table1 needs the input-design and identification crates (dp-optimizer, lsq-ident), \
             which are not implemented yet; nothing was generated"
        ),
        Some(other) => bail!("unknown command `{other}`\n{USAGE}"),
    }
}
