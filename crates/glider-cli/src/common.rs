//! What every subcommand shares: the vehicle file, the initial steady glide, output files
//! checked before the work and written together at the end ([`Outputs`]: temporary files
//! renamed, so a failure leaves nothing).
use anyhow::{Context, Result};
use clap::Args;
use glider_model::steady::{SteadyGlide, steady_glide};
use glider_model::{GlideSpec, VehicleFile};
use std::io::Write;
use std::path::PathBuf;

/// `--params`: the vehicle file.
#[derive(Debug, Clone, Args)]
pub struct ParamsArg {
    /// Vehicle parameter file (TOML: (vehicle), (hydrodynamics), optional (ballast)).
    /// Default: the report's glider, identical to params/report-glider.toml.
    #[arg(long, value_name = "FILE")]
    pub params: Option<PathBuf>,
}

impl ParamsArg {
    /// Loads and validates the vehicle file.
    pub fn load(&self) -> Result<VehicleFile> {
        match &self.params {
            Some(p) => Ok(VehicleFile::from_path(p)?),
            None => Ok(VehicleFile::report()),
        }
    }
}

/// The initial steady glide of every run.
#[derive(Debug, Clone, Args)]
pub struct InitialGlide {
    /// Glide-path angle of the initial steady glide (deg) (negative: descending).
    #[arg(long, value_name = "XI", default_value_t = -30.0, allow_hyphen_values = true)]
    pub glide_angle_deg: f64,
    /// Speed of the initial steady glide [m/s].
    #[arg(long, value_name = "V", default_value_t = 0.4)]
    pub speed: f64,
}

impl InitialGlide {
    /// The steady glide and, for a twin-engine vehicle, the fills that hold it.
    pub fn solve(&self, file: &VehicleFile) -> Result<(SteadyGlide, Option<(f64, f64)>)> {
        let glide = steady_glide(
            &file.vehicle,
            &file.hydrodynamics,
            self.glide_angle_deg.to_radians(),
            GlideSpec::Speed(self.speed),
        )
        .context("initial steady glide")?;
        let fills = match file.engines()? {
            Some(e) => {
                Some(glider_model::steady::twin_fills(&file.vehicle, &e, &glide).context("initial steady glide")?)
            }
            None => None,
        };
        Ok((glide, fills))
    }
}

pub use crate::outputs::Outputs;

/// An error naming the first non-finite value of `values` (`(name, value)` pairs) of `what`:
/// a result is finite or it is not reported.
pub fn ensure_finite(what: &str, values: impl IntoIterator<Item = (String, f64)>) -> Result<()> {
    for (name, v) in values {
        if !v.is_finite() {
            anyhow::bail!(
                "{what}: {name} = {v}: the result is not finite (the data or the settings leave the range of a double)"
            );
        }
    }
    Ok(())
}

/// An error and its causes on one line.
pub fn one_line(e: &anyhow::Error) -> String {
    let mut parts: Vec<String> = Vec::new();
    for cause in e.chain() {
        let s = cause.to_string().replace('\n', " ");
        if !parts.iter().any(|p| p.contains(&s)) {
            parts.push(s);
        }
    }
    parts.join(": ")
}

/// Writes `text` to stdout. A closed pipe (`glider simulate | head`) ends the program quietly,
/// as the reader has all it wants.
pub fn print_stdout(text: &str) -> Result<()> {
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => std::process::exit(0),
        r => Ok(r.context("stdout")?),
    }
}

/// Prints one JSON object on stdout.
pub fn print_json(value: &serde_json::Value) -> Result<()> {
    let mut text = serde_json::to_string_pretty(value)?;
    text.push('\n');
    print_stdout(&text)
}

/// Parses a comma-separated list of numbers.
pub fn parse_list(flag: &str, text: &str) -> Result<Vec<f64>> {
    text.split(',').map(|s| s.trim().parse::<f64>().with_context(|| format!("{flag}: `{s}` is not a number"))).collect()
}

/// The progress bar of reading many Slocum files: on stderr when it is a terminal and the
/// reading lasts more than a second (a pipe, a CI log or a quick read shows none; the data on
/// stdout are never touched).
pub fn reading_progress() -> Option<slocum_dbd::Progress> {
    use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
    use std::io::IsTerminal as _;
    if !std::io::stderr().is_terminal() {
        return None;
    }
    let bar = ProgressBar::with_draw_target(None, ProgressDrawTarget::hidden());
    bar.set_style(
        ProgressStyle::with_template("reading [{bar:40}] {pos}/{len} files, {elapsed} (eta {eta})")
            .expect("valid template")
            .progress_chars("=> "),
    );
    let started = std::time::Instant::now();
    let mut shown = false;
    Some(Box::new(move |done: usize, total: usize| {
        if !shown && started.elapsed().as_secs_f64() > 1.0 {
            bar.set_draw_target(ProgressDrawTarget::stderr());
            shown = true;
        }
        bar.set_length(total as u64);
        bar.set_position(done as u64);
        if done == total {
            bar.finish_and_clear();
        }
    }))
}
