//! One Slocum binary file: its kind (from the extension), header, sensor list (in the file or
//! from the cache folder) and data cycles.
use crate::decode::{self, ByteOrder, Ending, State};
use crate::error::{DbdError, Result};
use crate::header::Header;
use crate::sensors::{self, SensorList};
use crate::window::Window;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, OnceLock};

/// Which computer wrote a file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Computer {
    /// The flight computer (`.dbd`, `.sbd`, `.mbd` and compressed `.dcd`, `.scd`, `.mcd`);
    /// its clock is `m_present_time`.
    Flight,
    /// The science computer (`.ebd`, `.tbd`, `.nbd` and compressed `.ecd`, `.tcd`, `.ncd`);
    /// its clock is `sci_m_present_time`.
    Science,
}

impl Computer {
    /// The sensor holding the computer's clock (seconds since 1970-01-01 UTC).
    pub fn time_sensor(self) -> &'static str {
        match self {
            Computer::Flight => "m_present_time",
            Computer::Science => "sci_m_present_time",
        }
    }
}

/// The kind of a file, from its extension (case ignored).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FileKind {
    /// The computer that wrote it.
    pub computer: Computer,
    /// The whole file is LZ4-compressed (second letter `c`).
    pub compressed: bool,
    /// The uncompressed extension's letter: `d`/`e` (all sensors), `s`/`t` (short, the
    /// surfacing subset), `m`/`n` (medium).
    pub letter: char,
}

impl FileKind {
    /// The kind of `path`, `None` for other extensions.
    pub fn of(path: &Path) -> Option<Self> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        let b = ext.as_bytes();
        if b.len() != 3 || b[2] != b'd' || !(b[1] == b'b' || b[1] == b'c') {
            return None;
        }
        let computer = match b[0] {
            b'd' | b's' | b'm' => Computer::Flight,
            b'e' | b't' | b'n' => Computer::Science,
            _ => return None,
        };
        Some(Self { computer, compressed: b[1] == b'c', letter: b[0] as char })
    }
}

/// The Slocum binary files in `dir` (every kind, by extension), sorted by name.
pub fn files_in(dir: &Path) -> Result<Vec<PathBuf>> {
    let entries = std::fs::read_dir(dir).map_err(|e| DbdError::io(dir, e))?;
    let mut files = Vec::new();
    for e in entries {
        let p = e.map_err(|e| DbdError::io(dir, e))?.path();
        if p.is_file() && FileKind::of(&p).is_some() {
            files.push(p);
        }
    }
    files.sort();
    Ok(files)
}

/// Sensor lists already read, by CRC: the files of one mission share one or two lists.
pub type ListCache = HashMap<String, Arc<SensorList>>;

/// The most bytes the header, the sensor list and the known-bytes cycle may take before the
/// data cycles: 8 MiB (a header is about 1 KiB, a list of 3,000 sensors about 200 KiB).
pub const MAX_PREFIX: usize = 8 << 20;

/// An opened file: header and sensor list parsed; the data cycles are read from the file as
/// they are walked ([`crate::window`]), so memory holds one chunk and one cycle, not the file.
#[derive(Debug, Clone)]
pub struct DbdFile {
    path: PathBuf,
    kind: FileKind,
    header: Header,
    sensors: Arc<SensorList>,
    data_start: usize,
    order: ByteOrder,
    ending: OnceLock<Ending>,
    /// For a compressed file: where its last block is cut, once the file has been read to its
    /// end (`None` inside: a whole file, or one not yet read to its end).
    lz4_cut: OnceLock<Option<String>>,
}

impl DbdFile {
    /// Opens `path`. A factored-out sensor list is read from `cache_dir`; a list the file
    /// carries is written there as `<crc>.cac` when it is not there yet.
    pub fn open(path: &Path, cache_dir: Option<&Path>) -> Result<Self> {
        Self::open_with(path, cache_dir, &mut ListCache::new())
    }

    /// [`DbdFile::open`], reusing (and adding to) the lists in `lists`.
    pub fn open_with(path: &Path, cache_dir: Option<&Path>, lists: &mut ListCache) -> Result<Self> {
        let kind = FileKind::of(path).ok_or_else(|| DbdError::UnknownKind { path: path.to_path_buf() })?;
        let mut window = Window::open(path, kind.compressed)?;
        window.ensure(MAX_PREFIX)?;
        let whole = window.at_eof();
        let lz4_cut = if whole { window.lz4_cut() } else { None };
        let data = window.get(0, window.end().min(MAX_PREFIX));
        // A file longer than the prefix whose header or list does not end inside it.
        let beyond = |e: DbdError| match e {
            DbdError::Truncated { .. } if !whole => DbdError::Corrupt {
                path: path.to_path_buf(),
                offset: 0,
                what: format!(
                    "the header, sensor list and known-bytes cycle do not end within the first {} MiB: this is not a \
                     Slocum binary file",
                    MAX_PREFIX >> 20
                ),
            },
            e => e,
        };
        let (header, mut pos) = match (Header::parse(path, data).map_err(beyond), &lz4_cut) {
            (Ok(h), _) => h,
            // A compressed file cut before its header's end: say so, not that the header is short.
            (Err(_), Some(cut)) => {
                return Err(DbdError::Truncated {
                    path: path.to_path_buf(),
                    offset: 0,
                    what: format!("{cut}, and the blocks before it do not hold the whole header (compressed file)"),
                });
            }
            (Err(e), None) => return Err(e),
        };
        let crc = header.sensor_list_crc.as_ref().map(|c| c.to_ascii_lowercase());
        let sensors = if header.sensor_list_factored {
            let crc = crc.clone().ok_or_else(|| DbdError::Header {
                path: path.to_path_buf(),
                line: header.tags.len(),
                message: "the sensor list is factored out but the header has no sensor_list_crc".into(),
            })?;
            match lists.get(&crc) {
                Some(l) => l.clone(),
                None => {
                    let dir =
                        cache_dir.ok_or_else(|| DbdError::NoCacheDir { path: path.to_path_buf(), crc: crc.clone() })?;
                    let l = sensors::read_cache(path, dir, &crc, header.total_num_sensors, header.sensors_per_cycle)?;
                    lists.entry(crc).or_insert(Arc::new(l)).clone()
                }
            }
        } else {
            let (l, len) = SensorList::parse(path, &data[pos..], header.total_num_sensors, header.sensors_per_cycle)?;
            if let (Some(dir), Some(crc)) = (cache_dir, &crc) {
                sensors::write_cache(dir, crc, &data[pos..pos + len])?;
            }
            pos += len;
            let l = Arc::new(l);
            if let Some(crc) = crc {
                lists.entry(crc).or_insert(l.clone());
            }
            l
        };
        let (order, data_start) = decode::known_bytes(path, data, pos).map_err(beyond)?;
        let cut = OnceLock::new();
        if whole {
            let _ = cut.set(lz4_cut);
        }
        Ok(Self {
            path: path.to_path_buf(),
            kind,
            header,
            sensors,
            data_start,
            order,
            ending: OnceLock::new(),
            lz4_cut: cut,
        })
    }

    /// How its data cycles end: known after a [`DbdFile::scan`], else found by one pass over
    /// the cycles (an error for a byte that is neither a cycle tag nor the end tag).
    pub fn ending(&self) -> Result<&Ending> {
        if let Some(e) = self.ending.get() {
            return Ok(e);
        }
        let all = vec![usize::MAX; self.sensors.cycle.len()];
        let mut window = Window::open(&self.path, self.kind.compressed)?;
        let e =
            decode::scan(&self.path, &mut window, self.data_start, self.order, &self.sensors, &all, 0, |_, _, _| {
                Ok(())
            })?;
        self.note_cut(&window);
        Ok(self.ending.get_or_init(|| e))
    }

    /// What a user is told about a partial file, naming it (`None` for a whole one): a file
    /// that ends without the end tag, or inside a data cycle, or (compressed) inside its last
    /// block, is read to its last whole data cycle.
    pub fn warning(&self) -> Result<Option<String>> {
        let ending = self.ending()?;
        let cut = self.lz4_cut.get().cloned().flatten();
        let parts: Vec<String> = cut.into_iter().chain(ending.warning()).collect();
        Ok((!parts.is_empty()).then(|| format!("{}: {}", self.path.display(), parts.join("; "))))
    }

    /// The file's path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Its kind.
    pub fn kind(&self) -> FileKind {
        self.kind
    }

    /// Its header.
    pub fn header(&self) -> &Header {
        &self.header
    }

    /// Its sensor list.
    pub fn sensors(&self) -> &SensorList {
        &self.sensors
    }

    /// The sensor list, shared.
    pub(crate) fn sensors_arc(&self) -> Arc<SensorList> {
        self.sensors.clone()
    }

    /// Byte order of its values.
    pub fn byte_order(&self) -> ByteOrder {
        self.order
    }

    /// Walks the data cycles keeping the clock and the sensors `names` (those the file does not
    /// write are never updated). `visit(values, states)` sees, per data cycle, slot 0 the
    /// clock and slot `1 + i` the sensor `names[i]`: latest value and state in the cycle. The
    /// first data cycle (every sensor's initial value) is passed only with `keep_initial`.
    pub fn scan(
        &self,
        names: &[&str],
        keep_initial: bool,
        mut visit: impl FnMut(&[f64], &[State]) -> Result<()>,
    ) -> Result<()> {
        let mut slots = vec![usize::MAX; self.sensors.cycle.len()];
        let time = self.kind.computer.time_sensor();
        if self.sensors.cycle_position(time).is_none() {
            return Err(DbdError::NoClock { path: self.path.clone(), sensor: time });
        }
        for (slot, name) in std::iter::once(&time).chain(names).enumerate() {
            if let Some(k) = self.sensors.cycle_position(name) {
                // A name asked twice shares the first slot; the caller copies it.
                if slots[k] == usize::MAX {
                    slots[k] = slot;
                }
            }
        }
        let mut copies: Vec<(usize, usize)> = Vec::new();
        for (slot, name) in names.iter().enumerate() {
            if let Some(k) = self.sensors.cycle_position(name)
                && slots[k] != slot + 1
            {
                copies.push((slots[k], slot + 1));
            }
        }
        let n_slots = names.len() + 1;
        let mut v = vec![f64::NAN; n_slots];
        let mut s = vec![State::NotUpdated; n_slots];
        let mut window = Window::open(&self.path, self.kind.compressed)?;
        let ending = decode::scan(
            &self.path,
            &mut window,
            self.data_start,
            self.order,
            &self.sensors,
            &slots,
            n_slots,
            |cycle, values, states| {
                if cycle == 0 && !keep_initial {
                    return Ok(());
                }
                if copies.is_empty() {
                    return visit(values, states);
                }
                v.copy_from_slice(values);
                s.copy_from_slice(states);
                for &(from, to) in &copies {
                    v[to] = values[from];
                    s[to] = states[from];
                }
                visit(&v, &s)
            },
        )?;
        self.note_cut(&window);
        let _ = self.ending.set(ending);
        Ok(())
    }

    /// Keeps where a compressed file's last block is cut, once `window` has read it to its end
    /// (a walk that stopped at the end tag leaves the blocks after it unread and uncounted).
    fn note_cut(&self, window: &Window) {
        let _ = self.lz4_cut.set(if window.at_eof() { window.lz4_cut() } else { None });
    }

    /// First and last clock value and the number of data cycles passed by [`DbdFile::scan`].
    pub fn time_span(&self, keep_initial: bool) -> Result<(Option<(f64, f64)>, usize)> {
        let (mut first, mut last, mut n) = (None, f64::NAN, 0usize);
        self.scan(&[], keep_initial, |v, _| {
            n += 1;
            if v[0].is_finite() {
                first.get_or_insert(v[0]);
                last = v[0];
            }
            Ok(())
        })?;
        Ok((first.map(|f| (f, last)), n))
    }
}
