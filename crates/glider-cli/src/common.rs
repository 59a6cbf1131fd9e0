//! What every subcommand shares: the vehicle file, the initial steady glide, output files
//! written atomically (temporary file renamed at the end, so a failure leaves nothing).
use anyhow::{Context, Result};
use clap::Args;
use glider_model::steady::{SteadyGlide, steady_glide};
use glider_model::{GlideSpec, VehicleFile};
use std::io::Write;
use std::path::{Path, PathBuf};

/// `--params`: the vehicle file.
#[derive(Debug, Clone, Args)]
pub struct ParamsArg {
    /// Vehicle parameter file (TOML: [vehicle], [hydrodynamics], optional [ballast]).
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
    /// Glide-path angle of the initial steady glide [deg] (negative: descending).
    #[arg(long, value_name = "XI", default_value_t = -30.0, allow_negative_numbers = true)]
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

/// Writes `contents` to `path` atomically: a temporary file in the same folder, renamed when
/// complete. On any failure the temporary file is removed and `path` is untouched.
pub fn write_atomic(path: &Path, contents: &[u8]) -> Result<()> {
    let dir = path.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let name = path.file_name().with_context(|| format!("{}: not a file path", path.display()))?;
    let tmp = dir.join(format!(".{}.tmp-{}", name.to_string_lossy(), std::process::id()));
    let result = (|| -> Result<()> {
        let mut f = std::fs::File::create(&tmp).with_context(|| format!("{}: cannot create", path.display()))?;
        f.write_all(contents).with_context(|| format!("{}: cannot write", path.display()))?;
        f.sync_all().ok();
        std::fs::rename(&tmp, path).with_context(|| format!("{}: cannot write", path.display()))?;
        Ok(())
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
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

/// Prints one JSON object on stdout.
pub fn print_json(value: &serde_json::Value) -> Result<()> {
    let mut out = std::io::stdout().lock();
    serde_json::to_writer_pretty(&mut out, value)?;
    writeln!(out)?;
    Ok(())
}
