//! What every subcommand shares: the vehicle file, the initial steady glide, output files
//! checked before the work and written together at the end (temporary files renamed, so a
//! failure leaves nothing).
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

/// The files a command writes, committed together at the end.
///
/// Every path is checked before the work starts ([`Outputs::plan`]): its folder exists, it is
/// not a folder or a special file (a symbolic link is followed to its target), and no two
/// flags name the same file. The contents are then written to temporary files beside their
/// targets and renamed only when all of them are complete ([`Outputs::commit`]), so a failure
/// leaves no output and no existing file changed.
#[derive(Debug, Default)]
pub struct Outputs {
    /// (flag, the path as given, the file written).
    planned: Vec<(&'static str, PathBuf, PathBuf)>,
    ready: Vec<(usize, Vec<u8>)>,
}

impl Outputs {
    /// Checks the output paths given for each flag (`None`: the flag was not given).
    pub fn plan(items: &[(&'static str, Option<&PathBuf>)]) -> Result<Self> {
        let mut planned: Vec<(&'static str, PathBuf, PathBuf)> = Vec::new();
        for &(flag, path) in items {
            let Some(path) = path else { continue };
            let target = resolve(flag, path)?;
            if let Some((other, _, _)) = planned.iter().find(|(_, _, t)| *t == target) {
                anyhow::bail!("{other} and {flag} name the same file {}: give each output its own", path.display());
            }
            planned.push((flag, path.clone(), target));
        }
        Ok(Self { planned, ready: Vec::new() })
    }

    /// Sets the contents of the output of `flag` (which must have been planned with a path).
    pub fn put(&mut self, flag: &'static str, contents: Vec<u8>) {
        let i = self.planned.iter().position(|(f, _, _)| *f == flag).expect("the output was planned");
        self.ready.push((i, contents));
    }

    /// Writes every output: temporary files first, renamed when all are complete.
    pub fn commit(self) -> Result<()> {
        let mut temps: Vec<(PathBuf, &PathBuf, &PathBuf)> = Vec::new();
        let result = (|| -> Result<()> {
            for (i, contents) in &self.ready {
                let (_, given, target) = &self.planned[*i];
                let tmp = temporary(target);
                temps.push((tmp.clone(), given, target));
                let mut f =
                    std::fs::File::create(&tmp).with_context(|| format!("{}: cannot create", given.display()))?;
                f.write_all(contents).with_context(|| format!("{}: cannot write", given.display()))?;
                f.sync_all().with_context(|| format!("{}: cannot write", given.display()))?;
            }
            for (tmp, given, target) in &temps {
                std::fs::rename(tmp, target).with_context(|| format!("{}: cannot write", given.display()))?;
            }
            Ok(())
        })();
        if result.is_err() {
            for (tmp, _, _) in &temps {
                let _ = std::fs::remove_file(tmp);
            }
        }
        result
    }
}

/// The file an output path names: itself, or the target of a symbolic link; an error for a
/// folder, a special file (device, pipe, socket) or a missing folder.
fn resolve(flag: &str, path: &Path) -> Result<PathBuf> {
    let shown = path.display();
    let name = path.file_name().with_context(|| format!("{flag} {shown}: not a file path"))?;
    let is_link = std::fs::symlink_metadata(path).map(|m| m.file_type().is_symlink()).unwrap_or(false);
    let target = if is_link {
        std::fs::canonicalize(path).with_context(|| format!("{flag} {shown}: a symbolic link to nowhere"))?
    } else {
        let dir = path.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
        let dir = std::fs::canonicalize(dir)
            .with_context(|| format!("{flag} {shown}: the folder {} does not exist", dir.display()))?;
        dir.join(name)
    };
    match std::fs::metadata(&target) {
        Ok(m) if m.is_dir() => anyhow::bail!("{flag} {shown}: is a folder, not a file"),
        Ok(m) if !m.is_file() => {
            anyhow::bail!(
                "{flag} {shown}: not a regular file (a device, pipe or socket); omit {flag} to use stdout where the command allows it"
            )
        }
        _ => Ok(target),
    }
}

/// A temporary name beside `target`.
fn temporary(target: &Path) -> PathBuf {
    let name = target.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    target.with_file_name(format!(".{name}.tmp-{}", std::process::id()))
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
