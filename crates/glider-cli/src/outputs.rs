//! The files a command writes, committed together at the end.
//!
//! Every path is checked before the work starts ([`Outputs::plan`]): its folder exists, it is
//! not a folder or a special file (a symbolic link is followed to its target), and no two
//! flags name the same file. The contents are then written to temporary files beside their
//! targets (in memory first, or streamed row by row with [`Outputs::stream`]) and renamed only
//! when all of them are complete ([`Outputs::commit`]), so a failure leaves no output and no
//! existing file changed. An error, a panic, SIGINT or SIGTERM removes the temporary files;
//! only a kill that cannot be caught (SIGKILL, a power cut) can leave one, a hidden
//! `.NAME.tmp-PID-K` beside the target.
use anyhow::{Context, Result};
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// The temporary files of this process not yet renamed, for the signal handler.
static TEMPORARIES: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// Removes every temporary file of the process (the signal handler and [`Drop`]).
fn remove_temporaries() {
    let paths: Vec<PathBuf> = TEMPORARIES.lock().map(|mut t| std::mem::take(&mut *t)).unwrap_or_default();
    for p in paths {
        let _ = std::fs::remove_file(p);
    }
}

/// Installs the handler of SIGINT and SIGTERM (the `termination` feature of `ctrlc`): remove
/// what is half written, then exit with 128 + SIGINT, as the shell reports an interrupted
/// command. Called first thing in `main`, so a signal while the inputs are read exits the same
/// way as one during the run or the final write.
pub fn install_signal_handler() {
    static HANDLER: std::sync::Once = std::sync::Once::new();
    HANDLER.call_once(|| {
        let _ = ctrlc::set_handler(|| {
            remove_temporaries();
            std::process::exit(130);
        });
    });
}

/// Remembers a temporary file for the signal handler (before it is created).
fn register(path: &Path) {
    install_signal_handler();
    if let Ok(mut t) = TEMPORARIES.lock() {
        t.push(path.to_path_buf());
    }
}

/// Forgets a temporary file (renamed or removed).
fn unregister(path: &Path) {
    if let Ok(mut t) = TEMPORARIES.lock() {
        t.retain(|p| p != path);
    }
}

/// A file an output is streamed to (a temporary file, renamed by [`Outputs::commit`]).
pub struct Stream {
    index: usize,
    writer: BufWriter<File>,
}

impl Write for Stream {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.writer.write(buf)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.writer.flush()
    }
}

/// The files a command writes (see the module documentation).
#[derive(Debug, Default)]
pub struct Outputs {
    /// (flag, the path as given, the file written).
    planned: Vec<(&'static str, PathBuf, PathBuf)>,
    ready: Vec<(usize, Vec<u8>)>,
    /// Temporary files written and not yet renamed (index into `planned`, path).
    temps: Vec<(usize, PathBuf)>,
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
        Ok(Self { planned, ready: Vec::new(), temps: Vec::new() })
    }

    fn index(&self, flag: &str) -> usize {
        self.planned.iter().position(|(f, _, _)| *f == flag).expect("the output was planned")
    }

    /// Sets the contents of the output of `flag` (which must have been planned with a path).
    pub fn put(&mut self, flag: &'static str, contents: Vec<u8>) {
        let i = self.index(flag);
        self.ready.push((i, contents));
    }

    /// Opens the temporary file of the output of `flag` for writing row by row; hand it back
    /// with [`Outputs::finish`].
    pub fn stream(&mut self, flag: &'static str) -> Result<Stream> {
        let i = self.index(flag);
        let tmp = self.create_temporary(i)?;
        let given = &self.planned[i].1;
        let f = File::create(&tmp).with_context(|| format!("{}: cannot create", given.display()))?;
        Ok(Stream { index: i, writer: BufWriter::with_capacity(1 << 16, f) })
    }

    /// Completes a streamed output (flushed and synced; renamed by [`Outputs::commit`]).
    pub fn finish(&mut self, stream: Stream) -> Result<()> {
        let given = self.planned[stream.index].1.display().to_string();
        let f =
            stream.writer.into_inner().map_err(|e| e.into_error()).with_context(|| format!("{given}: cannot write"))?;
        f.sync_all().with_context(|| format!("{given}: cannot write"))?;
        Ok(())
    }

    /// A registered temporary name for output `i` (created by the caller).
    fn create_temporary(&mut self, i: usize) -> Result<PathBuf> {
        let tmp = temporary(&self.planned[i].2, i);
        register(&tmp);
        self.temps.push((i, tmp.clone()));
        Ok(tmp)
    }

    /// Writes every output: temporary files first, renamed when all are complete.
    pub fn commit(mut self) -> Result<()> {
        let ready = std::mem::take(&mut self.ready);
        for (i, contents) in &ready {
            let tmp = self.create_temporary(*i)?;
            let given = &self.planned[*i].1;
            let mut f = File::create(&tmp).with_context(|| format!("{}: cannot create", given.display()))?;
            f.write_all(contents).with_context(|| format!("{}: cannot write", given.display()))?;
            f.sync_all().with_context(|| format!("{}: cannot write", given.display()))?;
        }
        while let Some((i, tmp)) = self.temps.first().cloned() {
            let (_, given, target) = &self.planned[i];
            std::fs::rename(&tmp, target).with_context(|| format!("{}: cannot write", given.display()))?;
            unregister(&tmp);
            self.temps.remove(0);
        }
        Ok(())
    }
}

impl Drop for Outputs {
    /// Removes the temporary files of an output that was not committed (an error, a panic).
    fn drop(&mut self) {
        for (_, tmp) in self.temps.drain(..) {
            let _ = std::fs::remove_file(&tmp);
            unregister(&tmp);
        }
    }
}

/// The file an output path names: itself, or the target of a symbolic link; an error for a
/// folder, a special file (device, pipe, socket), a missing folder or a path ending in `/`.
fn resolve(flag: &str, path: &Path) -> Result<PathBuf> {
    let shown = path.display();
    if path.as_os_str().to_string_lossy().ends_with(std::path::MAIN_SEPARATOR) {
        anyhow::bail!("{flag} {shown}: ends with a `/`, which names a folder: give a file name");
    }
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

/// The longest file name most file systems allow (bytes).
const MAX_NAME_BYTES: usize = 255;

/// A temporary name beside `target` for output `k`: `.NAME.tmp-PID-K`, with NAME shortened
/// (at a character boundary) so that the whole name fits in 255 bytes.
fn temporary(target: &Path, k: usize) -> PathBuf {
    let name = target.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let suffix = format!(".tmp-{}-{k}", std::process::id());
    let mut keep = name.len().min(MAX_NAME_BYTES - 1 - suffix.len());
    while !name.is_char_boundary(keep) {
        keep -= 1;
    }
    target.with_file_name(format!(".{}{suffix}", &name[..keep]))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Temporary names fit in 255 bytes whatever the target's name, and differ per output.
    #[test]
    fn temporary_names_fit_the_file_system() {
        for len in [1, 200, 245, 250, 255] {
            let t = temporary(Path::new(&"é".repeat(len / 2)).with_extension("csv").as_path(), 3);
            let n = t.file_name().unwrap().len();
            assert!(n <= 255, "{len}: {n}");
        }
        assert_ne!(temporary(Path::new("/d/x.csv"), 0), temporary(Path::new("/d/x.csv"), 1));
    }
}
