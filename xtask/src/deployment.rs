//! `cargo xtask make-deployment`: a long Slocum deployment for the whole-deployment benchmark,
//! made of copies of the shipped comet files, copy k shifted by k times the mission's span (plus
//! ten minutes) and given its own segment names, so that the copies follow each other in time
//! as one glider's segments do. Every value of a `timestamp` sensor (the clocks and the
//! sensors' own timestamps) is moved by the shift in the binary cycles; nothing else changes,
//! so each copy calibrates as the comet log does.
use anyhow::{Context, Result, bail};
use slocum_dbd::decode::{ByteOrder, read_value};
use slocum_dbd::{DbdFile, files_in};
use std::path::Path;

/// Writes `copies` copies of the comet files and their cache folder under `out`.
pub fn make(root: &Path, copies: usize, out: &Path) -> Result<()> {
    let dbd = root.join("tests/data/comet-2016-174/dbd");
    let cache = dbd.join("cache");
    let files: Vec<_> = files_in(&dbd)?.into_iter().filter(|p| p.extension().is_some_and(|e| e != "cac")).collect();
    let (mut first, mut last) = (f64::INFINITY, f64::NEG_INFINITY);
    for f in &files {
        if let (Some((a, b)), _) = DbdFile::open(f, Some(&cache))?.time_span(true)? {
            (first, last) = (first.min(a), last.max(b));
        }
    }
    let shift = (last - first + 600.0).ceil();
    std::fs::create_dir_all(out.join("cache")).with_context(|| out.display().to_string())?;
    for e in std::fs::read_dir(&cache)? {
        let p = e?.path();
        std::fs::copy(&p, out.join("cache").join(p.file_name().expect("a file")))?;
    }
    for k in 0..copies {
        for f in &files {
            let file = DbdFile::open(f, Some(&cache))?;
            let bytes =
                shifted(&std::fs::read(f)?, &file, k as f64 * shift, k).with_context(|| format!("{}", f.display()))?;
            let name = f.file_name().and_then(|n| n.to_str()).expect("a file name");
            std::fs::write(out.join(format!("c{k:04}-{name}")), bytes)?;
        }
    }
    eprintln!(
        "make-deployment: {} files ({copies} copies of {}, {:.1} h each, shifted by {shift} s) in {}",
        copies * files.len(),
        files.len(),
        (last - first) / 3600.0,
        out.display()
    );
    Ok(())
}

/// The file's bytes with every positive `timestamp` value moved by `dt` and its segment named
/// after copy `k`.
fn shifted(bytes: &[u8], file: &DbdFile, dt: f64, k: usize) -> Result<Vec<u8>> {
    let order = file.byte_order();
    let known = match order {
        ByteOrder::Big => [b's', b'a', 0x12, 0x34],
        ByteOrder::Little => [b's', b'a', 0x34, 0x12],
    };
    let start = bytes.windows(4).position(|w| w == known).context("no known-bytes cycle")?;
    let list = file.sensors();
    let sizes: Vec<usize> = list.cycle.iter().map(|&i| list.sensors[i].bytes).collect();
    let clock: Vec<bool> =
        list.cycle.iter().map(|&i| list.sensors[i].units == "timestamp" && list.sensors[i].bytes == 8).collect();
    let mut data = bytes[start..].to_vec();
    let state_bytes = sizes.len().div_ceil(4);
    let mut pos = 16;
    while pos < data.len() && data[pos] == b'd' {
        let states = pos + 1;
        let mut cursor = states + state_bytes;
        for (j, size) in sizes.iter().enumerate() {
            let s = (data[states + j / 4] >> (6 - 2 * (j % 4))) & 3;
            if s != 2 {
                continue;
            }
            if cursor + size > data.len() {
                bail!("a cycle cut at byte {cursor}");
            }
            if clock[j] {
                let v = read_value(&data[cursor..cursor + 8], order);
                if v > 0.0 {
                    let moved = match order {
                        ByteOrder::Big => (v + dt).to_be_bytes(),
                        ByteOrder::Little => (v + dt).to_le_bytes(),
                    };
                    data[cursor..cursor + 8].copy_from_slice(&moved);
                }
            }
            cursor += size;
        }
        pos = cursor;
    }
    let header = std::str::from_utf8(&bytes[..start]).context("the header and sensor list are text")?;
    let segment = &file.header().full_filename;
    let renamed =
        header.replacen(&format!("full_filename:    {segment}"), &format!("full_filename:    {segment}-c{k:04}"), 1);
    if renamed == header {
        bail!("no `full_filename:    {segment}` line in the header");
    }
    Ok([renamed.as_bytes(), &data].concat())
}

#[cfg(test)]
mod tests {
    use slocum_dbd::{Mission, ReadOptions};

    /// Two copies: every series twice, the second copy's times the first's plus the shift,
    /// the values unchanged, and the segments distinct.
    #[test]
    fn copies_follow_each_other_with_the_same_values() {
        let root = crate::root();
        let out = std::env::temp_dir().join(format!("xtask-deployment-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&out);
        super::make(&root, 2, &out).unwrap();
        let read = |dir: &std::path::Path, cache: std::path::PathBuf| {
            let files = slocum_dbd::files_in(dir).unwrap();
            let mut m =
                Mission::open(&files, ReadOptions { cache_dir: Some(cache), ..ReadOptions::default() }).unwrap();
            (m.series(&["sci_water_pressure", "m_pitch"]).unwrap(), m.segments().len())
        };
        let dbd = root.join("tests/data/comet-2016-174/dbd");
        let (one, segments) = read(&dbd, dbd.join("cache"));
        let (two, segments2) = read(&out, out.join("cache"));
        assert_eq!(segments2, 2 * segments);
        for (a, b) in one.iter().zip(&two) {
            let n = a.time.len();
            assert_eq!(b.time.len(), 2 * n, "{}", a.name);
            assert_eq!(&b.value[..n], &a.value[..]);
            assert_eq!(&b.value[n..], &a.value[..]);
            let shift = b.time[n] - a.time[0];
            assert!(shift > a.time[n - 1] - a.time[0], "the second copy starts after the first ends");
            for i in 0..n {
                assert_eq!(b.time[n + i], a.time[i] + shift, "{} at {i}", a.name);
            }
        }
        let _ = std::fs::remove_dir_all(&out);
    }
}
