//! Many files read as one data set: flight and science files of one segment paired, each
//! sensor taken from the computer that logs it (the science computer for a sensor a science
//! file writes, the flight computer otherwise), series merged in time order.
//!
//! Memory stays bounded by the requested sensors: a file is read, its requested sensors
//! kept, and the file dropped before the next is read.
use crate::decode::State;
use crate::error::{DbdError, Result};
use crate::file::{Computer, DbdFile, FileKind, ListCache};
use crate::header::Header;
use crate::interp::{Outside, interpolate};
use crate::nmea;
use crate::sensors::SensorList;
use std::path::{Path, PathBuf};
use std::sync::{Arc, OnceLock};

/// How files are read.
#[derive(Debug, Clone, PartialEq)]
pub struct ReadOptions {
    /// Folder of the sensor-list cache files (`<crc>.cac`); lists carried by files are
    /// written there.
    pub cache_dir: Option<PathBuf>,
    /// Keep the first data cycle of each file (the initial value of every sensor), which is
    /// skipped by default as dbdreader does.
    pub keep_initial_cycle: bool,
    /// Convert NMEA latitudes and longitudes to decimal degrees and drop placeholders
    /// (default true).
    pub nmea_to_decimal: bool,
    /// A file that cannot be read is left out (and listed by [`Mission::skipped`]) instead of
    /// being an error.
    pub skip_bad_files: bool,
}

impl Default for ReadOptions {
    fn default() -> Self {
        Self { cache_dir: None, keep_initial_cycle: false, nmea_to_decimal: true, skip_bad_files: false }
    }
}

/// One file of a mission, as its header describes it.
#[derive(Debug, Clone)]
pub struct Entry {
    /// The file.
    pub path: PathBuf,
    /// Its kind.
    pub kind: FileKind,
    /// Its header.
    pub header: Header,
    /// Its sensor list.
    pub sensors: Arc<SensorList>,
    /// For a partial file (no end tag, or cut inside a cycle): what is read of it, naming it;
    /// known once the file is read ([`Mission::warnings`] reads what is not).
    partial: OnceLock<Option<String>>,
}

/// The files of one segment (same `full_filename`), by computer (indices into
/// [`Mission::files`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Segment {
    /// The segment name, e.g. `comet-2016-174-5-0`.
    pub name: String,
    /// Flight-computer files.
    pub flight: Vec<usize>,
    /// Science-computer files.
    pub science: Vec<usize>,
}

/// One sensor along the mission: its values in the cycles that updated it (new or same value),
/// in time order.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Sensor name.
    pub name: String,
    /// Units (`deg` after NMEA conversion).
    pub units: String,
    /// Clock of the cycle of each value `[s]` since 1970-01-01 UTC.
    pub time: Vec<f64>,
    /// The values.
    pub value: Vec<f64>,
}

/// Data cycles that updated at least one requested sensor, in time order.
#[derive(Debug, Clone, PartialEq)]
pub struct Rows {
    /// Requested sensors.
    pub names: Vec<String>,
    /// Clock of each row `[s]`.
    pub time: Vec<f64>,
    /// `cells[r * names.len() + i]`: the value of `names[i]` in row `r`, if updated.
    pub cells: Vec<Option<f64>>,
}

/// One file's (time, value) pairs of one sensor: (file index, pairs).
type FilePart = (usize, Vec<(f64, f64)>);

/// What is told of the reading's progress: `(files read, files to read)` after each file.
pub type Progress = Box<dyn FnMut(usize, usize) + Send>;

/// Files opened for reading as one data set.
pub struct Mission {
    files: Vec<Entry>,
    skipped: Vec<DbdError>,
    repeated: Vec<String>,
    options: ReadOptions,
    lists: ListCache,
    progress: Option<Progress>,
}

impl std::fmt::Debug for Mission {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Mission")
            .field("files", &self.files)
            .field("skipped", &self.skipped)
            .field("options", &self.options)
            .field("progress", &self.progress.as_ref().map(|_| "set"))
            .finish_non_exhaustive()
    }
}

impl Mission {
    /// Opens the files (headers and sensor lists; data is read when asked for), ordered by
    /// their segment's short name and computer.
    pub fn open(paths: &[PathBuf], options: ReadOptions) -> Result<Self> {
        if paths.is_empty() {
            return Err(DbdError::NoFiles);
        }
        let mut lists = ListCache::new();
        let mut files = Vec::new();
        let mut skipped = Vec::new();
        for path in paths {
            match DbdFile::open_with(path, options.cache_dir.as_deref(), &mut lists) {
                Ok(f) => files.push(Entry {
                    path: path.clone(),
                    kind: f.kind(),
                    header: f.header().clone(),
                    sensors: f.sensors_arc(),
                    partial: OnceLock::new(),
                }),
                Err(e) if options.skip_bad_files => skipped.push(e),
                Err(e) => return Err(e),
            }
        }
        files.sort_by(|a, b| {
            (&a.header.the8x3_filename, &a.header.full_filename, a.kind.computer, a.kind.letter).cmp(&(
                &b.header.the8x3_filename,
                &b.header.full_filename,
                b.kind.computer,
                b.kind.letter,
            ))
        });
        if files.is_empty() {
            return Err(DbdError::NoFiles);
        }
        // A segment's file given twice (the same path, a link or a copy, or the file and its
        // compressed form) holds the same cycles: read once, and said.
        let mut repeated = Vec::new();
        files.dedup_by(|later, kept| {
            let same = later.header.full_filename == kept.header.full_filename
                && later.kind.computer == kept.kind.computer
                && later.kind.letter == kept.kind.letter;
            if same {
                repeated.push(format!(
                    "{} repeats segment {} of {} (the same computer and file kind): read once",
                    later.path.display(),
                    later.header.full_filename,
                    kept.path.display()
                ));
            }
            same
        });
        Ok(Self { files, skipped, repeated, options, lists, progress: None })
    }

    /// Tells `progress` `(files read, files to read)` after each file a read goes through (a
    /// progress bar over a long deployment).
    pub fn set_progress(&mut self, progress: Progress) {
        self.progress = Some(progress);
    }

    /// The files read, in order.
    pub fn files(&self) -> &[Entry] {
        &self.files
    }

    /// The files left out for repeating a segment another file holds (one line each, naming
    /// both): the same path twice, a link or copy, or a file beside its compressed form.
    pub fn repeated(&self) -> &[String] {
        &self.repeated
    }

    /// What is read of each partial file (one line per file, naming it): a file that ends
    /// without the end tag or inside a data cycle is read to its last whole cycle. Files not
    /// read yet are walked once for it (one that cannot be decoded is reported when read).
    /// Then the [`repeated`](Self::repeated) files.
    pub fn warnings(&self) -> Vec<String> {
        self.files
            .iter()
            .filter_map(|f| {
                f.partial
                    .get_or_init(|| {
                        let opened = DbdFile::open(&f.path, self.options.cache_dir.as_deref()).ok()?;
                        opened.warning().ok().flatten()
                    })
                    .clone()
            })
            .chain(self.repeated.iter().cloned())
            .collect()
    }

    /// The files left out with [`ReadOptions::skip_bad_files`], with why.
    pub fn skipped(&self) -> &[DbdError] {
        &self.skipped
    }

    /// Flight and science files paired by segment, in file order.
    pub fn segments(&self) -> Vec<Segment> {
        let mut out: Vec<Segment> = Vec::new();
        for (i, f) in self.files.iter().enumerate() {
            let name = &f.header.full_filename;
            let k = match out.iter().position(|s| &s.name == name) {
                Some(k) => k,
                None => {
                    out.push(Segment { name: name.clone(), flight: vec![], science: vec![] });
                    out.len() - 1
                }
            };
            match f.kind.computer {
                Computer::Flight => out[k].flight.push(i),
                Computer::Science => out[k].science.push(i),
            }
        }
        out
    }

    /// The computer a sensor is read from: science when a science file writes it, flight when
    /// only flight files do, `None` when no file writes it.
    pub fn source(&self, name: &str) -> Option<Computer> {
        let writes =
            |c: Computer| self.files.iter().any(|f| f.kind.computer == c && f.sensors.cycle_position(name).is_some());
        if writes(Computer::Science) {
            Some(Computer::Science)
        } else if writes(Computer::Flight) {
            Some(Computer::Flight)
        } else {
            None
        }
    }

    /// Units of a sensor (`deg` for converted NMEA positions).
    pub fn units(&self, name: &str) -> Option<String> {
        let s = self.files.iter().find_map(|f| f.sensors.find(name))?;
        if self.options.nmea_to_decimal && nmea::nmea_limit(s).is_some() {
            Some("deg".into())
        } else {
            Some(s.units.clone())
        }
    }

    /// Each file with the requested sensors it is the source of (positions into `names`).
    fn plan(&self, names: &[&str]) -> Result<Vec<Vec<usize>>> {
        let sources: Vec<Computer> = names
            .iter()
            .map(|n| self.source(n).ok_or_else(|| DbdError::UnknownSensor { name: n.to_string() }))
            .collect::<Result<_>>()?;
        Ok(self.files.iter().map(|f| (0..names.len()).filter(|&i| sources[i] == f.kind.computer).collect()).collect())
    }

    /// Reads every file that is the source of some requested sensor; `visit(file, columns,
    /// values, states)` sees each data cycle (slot 0 the clock, slot `1 + k` the sensor
    /// `names[columns[k]]`). A file that fails is an error, or with `skip_bad_files` is left
    /// out whole: what `visit` collected from the files returned must be dropped, and then
    /// the files by [`Mission::drop_files`].
    fn read_files(
        &mut self,
        names: &[&str],
        mut visit: impl FnMut(usize, &[usize], &[f64], &[State]),
    ) -> Result<Vec<usize>> {
        let plan = self.plan(names)?;
        let mut bad: Vec<usize> = Vec::new();
        let total = plan.iter().filter(|c| !c.is_empty()).count();
        let mut done = 0;
        for (fi, columns) in plan.iter().enumerate() {
            if columns.is_empty() {
                continue;
            }
            if let Some(p) = &mut self.progress {
                p(done, total);
            }
            done += 1;
            let wanted: Vec<&str> = columns.iter().map(|&i| names[i]).collect();
            let read = DbdFile::open_with(&self.files[fi].path, self.options.cache_dir.as_deref(), &mut self.lists)
                .and_then(|f| {
                    f.scan(&wanted, self.options.keep_initial_cycle, |v, s| {
                        visit(fi, columns, v, s);
                        Ok(())
                    })?;
                    // The scan found how the file ends: its warning costs nothing now.
                    let _ = self.files[fi].partial.set(f.warning()?);
                    Ok(())
                });
            match read {
                Ok(()) => {}
                Err(e) if self.options.skip_bad_files => {
                    self.skipped.push(e);
                    bad.push(fi);
                }
                Err(e) => return Err(e),
            }
        }
        if let Some(p) = &mut self.progress {
            p(total, total);
        }
        Ok(bad)
    }

    /// Leaves out the files that failed (indices in increasing order).
    fn drop_files(&mut self, bad: &[usize]) {
        for &fi in bad.iter().rev() {
            self.files.remove(fi);
        }
    }

    /// The values of each sensor in `names` where a cycle updated it, merged over the files in
    /// time order.
    pub fn series(&mut self, names: &[&str]) -> Result<Vec<Series>> {
        let limits: Vec<Option<f64>> = names.iter().map(|n| self.nmea_limit(n)).collect();
        // Per sensor, per file: (time, value).
        let mut parts: Vec<Vec<FilePart>> = vec![Vec::new(); names.len()];
        let bad = self.read_files(names, |fi, columns, v, s| {
            for (k, &i) in columns.iter().enumerate() {
                if !updated(s[k + 1], v[k + 1]) {
                    continue;
                }
                let value = match limits[i] {
                    Some(limit) => match nmea::to_decimal(v[k + 1], limit) {
                        Some(d) => d,
                        None => continue,
                    },
                    None => v[k + 1],
                };
                let p = &mut parts[i];
                if p.last().is_none_or(|(f, _)| *f != fi) {
                    p.push((fi, Vec::new()));
                }
                p.last_mut().expect("pushed").1.push((v[0], value));
            }
        })?;
        for p in parts.iter_mut() {
            p.retain(|(f, _)| !bad.contains(f));
        }
        self.drop_files(&bad);
        Ok(names
            .iter()
            .zip(parts)
            .map(|(name, p)| {
                let mut all: Vec<(f64, f64)> = p.into_iter().flat_map(|(_, v)| v).collect();
                all.sort_by(|a, b| a.0.total_cmp(&b.0));
                let (time, value) = all.into_iter().unzip();
                Series { name: name.to_string(), units: self.units(name).unwrap_or_default(), time, value }
            })
            .collect())
    }

    /// One row per data cycle that updated at least one of `names`, merged over the files in
    /// time order.
    pub fn rows(&mut self, names: &[&str]) -> Result<Rows> {
        let limits: Vec<Option<f64>> = names.iter().map(|n| self.nmea_limit(n)).collect();
        let n = names.len();
        let mut rows: Vec<(f64, usize, Vec<Option<f64>>)> = Vec::new();
        let bad = self.read_files(names, |fi, columns, v, s| {
            let mut cells: Option<Vec<Option<f64>>> = None;
            for (k, &i) in columns.iter().enumerate() {
                if !updated(s[k + 1], v[k + 1]) {
                    continue;
                }
                let value = match limits[i] {
                    Some(limit) => nmea::to_decimal(v[k + 1], limit),
                    None => Some(v[k + 1]),
                };
                if value.is_some() {
                    cells.get_or_insert_with(|| vec![None; n])[i] = value;
                }
            }
            if let Some(c) = cells {
                rows.push((v[0], fi, c));
            }
        })?;
        rows.retain(|r| !bad.contains(&r.1));
        self.drop_files(&bad);
        rows.sort_by(|a, b| a.0.total_cmp(&b.0));
        let time = rows.iter().map(|r| r.0).collect();
        let cells = rows.into_iter().flat_map(|r| r.2).collect();
        Ok(Rows { names: names.iter().map(|s| s.to_string()).collect(), time, cells })
    }

    /// dbdreader's `get_sync`: the values of `base`, and each of `others` interpolated
    /// linearly in time onto them (NaN outside a sensor's time span). Returns the base
    /// series and one column per other sensor.
    pub fn sync(&mut self, base: &str, others: &[&str]) -> Result<(Series, Vec<Vec<f64>>)> {
        let names: Vec<&str> = std::iter::once(base).chain(others.iter().copied()).collect();
        let mut series = self.series(&names)?.into_iter();
        let b = series.next().expect("the base is first");
        let cols = series.map(|s| interpolate(&s.time, &s.value, &b.time, Outside::Nan)).collect();
        Ok((b, cols))
    }

    fn nmea_limit(&self, name: &str) -> Option<f64> {
        if !self.options.nmea_to_decimal {
            return None;
        }
        self.files.iter().find_map(|f| f.sensors.find(name)).and_then(nmea::nmea_limit)
    }

    /// The path of every file read.
    pub fn paths(&self) -> impl Iterator<Item = &Path> {
        self.files.iter().map(|f| f.path.as_path())
    }
}

/// Whether a sensor has a value in a cycle: a new value, or the same value as before (state 1,
/// which dbdreader and the vendor's dbd2asc report as a value too), once it has one.
fn updated(state: State, value: f64) -> bool {
    match state {
        State::New => true,
        State::Same => !value.is_nan(),
        State::NotUpdated => false,
    }
}
