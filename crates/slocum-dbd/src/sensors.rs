//! The sensor list: one line `s: T|F number index bytes name units` per sensor, either in
//! the file after the header or factored out into the cache file `<sensor_list_crc>.cac`
//! (the same lines), which the reader also writes when a file carries its list.
use crate::error::{DbdError, Result};
use std::path::{Path, PathBuf};

/// One sensor of the list.
#[derive(Debug, Clone, PartialEq)]
pub struct Sensor {
    /// Name (e.g. `m_pitch`).
    pub name: String,
    /// Units as the glider writes them (e.g. `rad`).
    pub units: String,
    /// Bytes of one value: 1 (signed integer), 2 (signed big- or little-endian integer),
    /// 4 (IEEE float) or 8 (IEEE double).
    pub bytes: usize,
    /// The glider's number of the sensor.
    pub number: usize,
    /// Position in the data cycle, `None` when the sensor is not written to this file.
    pub index: Option<usize>,
}

/// The sensors of one file, and those written in each data cycle in cycle order.
#[derive(Debug, Clone, PartialEq)]
pub struct SensorList {
    /// Every sensor of the list, in list order.
    pub sensors: Vec<Sensor>,
    /// `sensors[cycle[k]]` is the k-th sensor of a data cycle.
    pub cycle: Vec<usize>,
}

impl SensorList {
    /// Parses `count` sensor lines from the start of `bytes` (the file's own list or a cache
    /// file); returns the list and the offset after its last line. `sensors_per_cycle` is the
    /// header's count, checked against the lines.
    pub fn parse(path: &Path, bytes: &[u8], count: usize, sensors_per_cycle: usize) -> Result<(Self, usize)> {
        // A sensor line has at least 14 bytes: do not trust a corrupt count with the allocation.
        let mut sensors = Vec::with_capacity(count.min(bytes.len() / 14));
        let mut pos = 0usize;
        let err = |line: usize, message: String| DbdError::SensorList { path: path.to_path_buf(), line, message };
        for line_no in 1..=count {
            let end = bytes[pos..].iter().position(|&b| b == b'\n').ok_or_else(|| {
                if pos >= bytes.len() {
                    err(line_no, format!("the list ends after {} of {count} sensors", line_no - 1))
                } else {
                    err(line_no, "the line has no end".into())
                }
            })?;
            let text =
                std::str::from_utf8(&bytes[pos..pos + end]).map_err(|_| err(line_no, "not ASCII text".into()))?;
            sensors.push(parse_line(text).map_err(|m| err(line_no, m))?);
            pos += end + 1;
        }
        // A name listed twice would be read from the first line whatever the second says.
        let mut seen: std::collections::HashMap<&str, usize> = std::collections::HashMap::with_capacity(sensors.len());
        for (i, s) in sensors.iter().enumerate() {
            if let Some(first) = seen.insert(s.name.as_str(), i + 1) {
                return Err(err(i + 1, format!("sensor {} is listed again (first on line {first})", s.name)));
            }
        }
        let mut cycle: Vec<usize> = (0..sensors.len()).filter(|&i| sensors[i].index.is_some()).collect();
        cycle.sort_by_key(|&i| sensors[i].index);
        if cycle.len() != sensors_per_cycle {
            return Err(err(
                count,
                format!(
                    "{} sensors are marked as written (T) but the header says {sensors_per_cycle} per cycle",
                    cycle.len()
                ),
            ));
        }
        for (k, &i) in cycle.iter().enumerate() {
            if sensors[i].index != Some(k) {
                return Err(err(
                    i + 1,
                    format!(
                        "the cycle positions are not 0..{sensors_per_cycle}: {} has no position {k}",
                        sensors[i].name
                    ),
                ));
            }
        }
        Ok((Self { sensors, cycle }, pos))
    }

    /// The sensor of this name.
    pub fn find(&self, name: &str) -> Option<&Sensor> {
        self.sensors.iter().find(|s| s.name == name)
    }

    /// The position in the data cycle of the sensor of this name, when it is written.
    pub fn cycle_position(&self, name: &str) -> Option<usize> {
        self.find(name).and_then(|s| s.index)
    }
}

/// One sensor line: `s: T    0    0 1 cc_bpump_mode enum`.
fn parse_line(text: &str) -> std::result::Result<Sensor, String> {
    let f: Vec<&str> = text.split_whitespace().collect();
    if f.len() != 7 || f[0] != "s:" {
        return Err(format!("`{}` is not `s: T|F number index bytes name units`", text.trim()));
    }
    let used = match f[1] {
        "T" => true,
        "F" => false,
        other => return Err(format!("the written flag `{other}` is neither T nor F")),
    };
    let number = f[2].parse::<usize>().map_err(|_| format!("sensor number `{}` is not a count", f[2]))?;
    let index = f[3].parse::<i64>().map_err(|_| format!("cycle index `{}` is not an integer", f[3]))?;
    let bytes = f[4].parse::<usize>().ok().filter(|b| [1, 2, 4, 8].contains(b));
    let bytes = bytes.ok_or_else(|| format!("{}: value size `{}` is not 1, 2, 4 or 8 bytes", f[5], f[4]))?;
    let index = match (used, index) {
        (true, i) if i >= 0 => Some(i as usize),
        (true, i) => return Err(format!("{} is written (T) but has cycle index {i}", f[5])),
        (false, _) => None,
    };
    Ok(Sensor { name: f[5].to_string(), units: f[6].to_string(), bytes, number, index })
}

/// The cache file of `crc` in `dir`, its name in any case: the plain `<crc>.cac`, else the
/// LZ4-compressed `<crc>.ccc` that newer gliders write (`11D38BFD.CAC`, `11d38bfd.ccc` ...).
pub fn find_cache(dir: &Path, crc: &str) -> Option<PathBuf> {
    let lo = crc.to_ascii_lowercase();
    let plain = dir.join(format!("{lo}.cac"));
    if plain.is_file() {
        return Some(plain);
    }
    let mut found: Vec<PathBuf> = std::fs::read_dir(dir)
        .ok()?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            let name = p.file_name().and_then(|n| n.to_str()).map(str::to_ascii_lowercase);
            p.is_file() && (name == Some(format!("{lo}.cac")) || name == Some(format!("{lo}.ccc")))
        })
        .collect();
    // The plain list first, then by name: the same choice on every system.
    found.sort_by_key(|p| (!is_plain(p), p.clone()));
    found.into_iter().next()
}

/// Why no cache file of `crc` was found in `dir`: an entry of its name that is not a regular
/// file is named (a folder, a FIFO, a link to nothing), else the cache is missing.
fn not_a_cache(data_file: &Path, dir: &Path, crc: &str) -> DbdError {
    let lo = crc.to_ascii_lowercase();
    let odd = std::fs::read_dir(dir).ok().into_iter().flatten().filter_map(|e| e.ok().map(|e| e.path())).find(|p| {
        let name = p.file_name().and_then(|n| n.to_str()).map(str::to_ascii_lowercase);
        name == Some(format!("{lo}.cac")) || name == Some(format!("{lo}.ccc"))
    });
    let Some(p) = odd else {
        return DbdError::MissingCache { path: data_file.to_path_buf(), crc: lo, dir: dir.to_path_buf() };
    };
    let what = match std::fs::symlink_metadata(&p) {
        Ok(m) if m.file_type().is_symlink() && std::fs::metadata(&p).is_err() => "a link to nothing",
        _ => match std::fs::metadata(&p) {
            Ok(m) if m.is_dir() => "a folder",
            _ => "not a regular file",
        },
    };
    let source = std::io::Error::other(format!(
        "the sensor-list cache of {} (sensor_list_crc {lo}) is {what}, not a cache file",
        data_file.display()
    ));
    DbdError::Io { path: p, source }
}

/// The longest sensor-list cache file read: 8 MiB, the prefix a file's own list may take (a
/// list of 3,000 sensors is about 200 KiB).
pub const MAX_CACHE_BYTES: usize = 8 << 20;

/// Whether a cache file is the plain `.cac` (not the compressed `.ccc`).
fn is_plain(p: &Path) -> bool {
    p.extension().and_then(|e| e.to_str()).is_some_and(|e| e.eq_ignore_ascii_case("cac"))
}

/// Reads the cache file of `crc` from `dir`.
pub fn read_cache(data_file: &Path, dir: &Path, crc: &str, count: usize, per_cycle: usize) -> Result<SensorList> {
    let path = match find_cache(dir, crc) {
        Some(p) => p,
        None => return Err(not_a_cache(data_file, dir, crc)),
    };
    // A cache is a few hundred KiB: read at most the prefix a file's own list may take.
    let mut bytes = Vec::new();
    let file = std::fs::File::open(&path).map_err(|e| DbdError::io(&path, e))?;
    std::io::Read::read_to_end(&mut std::io::Read::take(file, MAX_CACHE_BYTES as u64 + 1), &mut bytes)
        .map_err(|e| DbdError::io(&path, e))?;
    if bytes.len() > MAX_CACHE_BYTES {
        return Err(DbdError::Corrupt {
            path,
            offset: 0,
            what: format!("longer than {} MiB: this is not a sensor-list cache file", MAX_CACHE_BYTES >> 20),
        });
    }
    let bytes = if is_plain(&path) {
        bytes
    } else {
        match crate::lz4::decompress(&path, &bytes)? {
            (text, None) => text,
            (_, Some(cut)) => {
                return Err(DbdError::Corrupt {
                    path,
                    offset: bytes.len(),
                    what: format!("the compressed cache file: {cut}"),
                });
            }
        }
    };
    // The counts come from the data file's header, not from the cache.
    let (list, end) = SensorList::parse(&path, &bytes, count, per_cycle).map_err(|e| match e {
        DbdError::SensorList { path, line, message } if message.contains("the header says") => DbdError::SensorList {
            path,
            line,
            message: message.replace("the header says", &format!("the header of {} says", data_file.display())),
        },
        e => e,
    })?;
    // A cache holds the list and nothing else: more lines than the header counts are not ignored.
    if let Some(extra) = bytes[end..].split(|&b| b == b'\n').position(|l| !l.iter().all(u8::is_ascii_whitespace)) {
        return Err(DbdError::SensorList {
            path,
            line: count + 1 + extra,
            message: format!(
                "the cache has more lines than the {count} sensors of the header's total_num_sensors (the data file {})",
                data_file.display()
            ),
        });
    }
    Ok(list)
}

/// Writes `lines` (a file's own sensor list, as it stands in the file) as the cache file
/// `<crc>.cac` in `dir`, unless a cache file of that CRC is there already. The text goes to
/// a temporary file renamed at the end, so a reader never sees half a cache file.
pub fn write_cache(dir: &Path, crc: &str, lines: &[u8]) -> Result<()> {
    if find_cache(dir, crc).is_some() {
        return Ok(());
    }
    let target = dir.join(format!("{}.cac", crc.to_ascii_lowercase()));
    let tmp = dir.join(format!(".{}.cac.tmp-{}", crc.to_ascii_lowercase(), std::process::id()));
    let result = std::fs::write(&tmp, lines).and_then(|()| std::fs::rename(&tmp, &target));
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(DbdError::CacheWrite { path: target, source: e });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_written_and_unwritten_sensors_in_cycle_order() {
        let text =
            b"s: T    0    1 4 m_pitch rad\ns: F    1   -1 8 m_lat lat\ns: T    2    0 8 m_present_time timestamp\n";
        let (l, end) = SensorList::parse(Path::new("a.cac"), text, 3, 2).unwrap();
        assert_eq!(end, text.len());
        assert_eq!(l.cycle, vec![2, 0]);
        assert_eq!(l.find("m_lat").unwrap().index, None);
        assert_eq!(l.cycle_position("m_pitch"), Some(1));
    }

    #[test]
    fn a_bad_size_names_the_line_and_sensor() {
        let e = SensorList::parse(Path::new("a.cac"), b"s: T 0 0 3 m_x X\n", 1, 1).unwrap_err();
        assert_eq!(e.to_string(), "a.cac: sensor list line 1: m_x: value size `3` is not 1, 2, 4 or 8 bytes");
    }

    #[test]
    fn a_short_list_says_how_many_lines_were_found() {
        let e = SensorList::parse(Path::new("a.cac"), b"s: T 0 0 4 m_x X\n", 2, 2).unwrap_err();
        assert_eq!(e.to_string(), "a.cac: sensor list line 2: the list ends after 1 of 2 sensors");
    }
}
