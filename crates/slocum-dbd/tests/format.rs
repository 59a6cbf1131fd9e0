//! Files written by the test writer (tests/common, from the format specification) read back:
//! every kind, both byte orders, every value size, the state bits, the cache folder, and the
//! exact messages for partial (truncated), corrupt and missing-cache files.
mod common;
use common::{Writer, compress, temp_dir};
use proptest::prelude::*;
use slocum_dbd::{DbdError, DbdFile, Mission, ReadOptions};
use std::path::{Path, PathBuf};

fn sensors() -> Vec<common::Spec> {
    vec![
        ("m_present_time", "timestamp", 8),
        ("m_pitch", "rad", 4),
        ("m_int1", "enum", 1),
        ("m_int2", "nodim", 2),
        ("m_lat", "lat", 8),
    ]
}

fn write(dir: &Path, name: &str, w: &Writer) -> PathBuf {
    let ext = Path::new(name).extension().unwrap().to_str().unwrap().to_string();
    let plain = ext.replace('c', "b");
    let mut bytes = w.bytes(&plain);
    if ext.as_bytes()[1] == b'c' {
        bytes = compress(&bytes, 300);
    }
    let p = dir.join(name);
    std::fs::write(&p, bytes).unwrap();
    p
}

fn three_cycles(time_sensor: &'static str) -> Writer {
    let mut s = sensors();
    s[0].0 = time_sensor;
    Writer::new(s)
        .cycle(vec![Some(100.0), Some(0.5), Some(-3.0), Some(-300.0), Some(5445.5)])
        .cycle(vec![Some(101.0), Some(0.25), None, Some(-300.0), Some(69696969.0)])
        .cycle(vec![Some(102.0), None, Some(7.0), Some(1234.0), Some(-1506.0)])
}

fn opts(cache: Option<&Path>) -> ReadOptions {
    ReadOptions { cache_dir: cache.map(Path::to_path_buf), ..ReadOptions::default() }
}

#[test]
fn every_kind_and_byte_order_reads_back() {
    let dir = temp_dir("kinds");
    for ext in ["dbd", "ebd", "sbd", "tbd", "mbd", "nbd", "dcd", "ecd", "scd", "tcd", "mcd", "ncd", "DBD", "EBD"] {
        for little in [false, true] {
            let science = matches!(ext.to_ascii_lowercase().as_bytes()[0], b'e' | b't' | b'n');
            let mut w = three_cycles(if science { "sci_m_present_time" } else { "m_present_time" });
            w.little_endian = little;
            let p = write(&dir, &format!("f{little}.{ext}"), &w);
            let mut m = Mission::open(std::slice::from_ref(&p), opts(None)).unwrap();
            let s = m.series(&["m_pitch", "m_int1", "m_int2", "m_lat"]).unwrap();
            // The first cycle (initial values) is skipped; cycle 1 updates m_int2 with the same
            // value (state 1), which counts as a value.
            assert_eq!((s[0].time.clone(), s[0].value.clone()), (vec![101.0], vec![0.25]), "{ext} {little}");
            assert_eq!((s[1].time.clone(), s[1].value.clone()), (vec![102.0], vec![7.0]), "{ext}");
            assert_eq!((s[2].time.clone(), s[2].value.clone()), (vec![101.0, 102.0], vec![-300.0, 1234.0]), "{ext}");
            // NMEA to decimal degrees; the placeholder 69696969 is dropped.
            assert_eq!(s[3].time, vec![102.0], "{ext}");
            assert!((s[3].value[0] - (-15.1)).abs() < 1e-12, "{ext}");
            assert_eq!(s[3].units, "deg");
        }
    }
}

#[test]
fn the_initial_cycle_is_kept_on_request() {
    let dir = temp_dir("initial");
    let p = write(&dir, "a.dbd", &three_cycles("m_present_time"));
    let o = ReadOptions { keep_initial_cycle: true, nmea_to_decimal: false, ..ReadOptions::default() };
    let mut m = Mission::open(&[p], o).unwrap();
    let s = m.series(&["m_pitch", "m_lat"]).unwrap();
    assert_eq!(s[0].value, vec![0.5, 0.25]);
    assert_eq!(s[1].value, vec![5445.5, 69696969.0, -1506.0]);
}

#[test]
fn files_merge_in_time_order_and_rows_leave_cells_empty() {
    let dir = temp_dir("merge");
    let early = three_cycles("m_present_time");
    let mut late = three_cycles("m_present_time");
    late.segment = "unit-2026-001-0-1".into();
    for c in late.cycles.iter_mut() {
        c[0] = c[0].map(|t| t + 10.0);
    }
    let a = write(&dir, "late.dbd", &late);
    let b = write(&dir, "early.dbd", &early);
    let mut m = Mission::open(&[a, b], opts(None)).unwrap();
    assert_eq!(m.segments().len(), 2);
    let s = m.series(&["m_pitch"]).unwrap();
    assert_eq!(s[0].time, vec![101.0, 111.0]);
    let r = m.rows(&["m_pitch", "m_int1"]).unwrap();
    assert_eq!(r.time, vec![101.0, 102.0, 111.0, 112.0]);
    assert_eq!(r.cells[..4], [Some(0.25), None, None, Some(7.0)]);
    let (base, cols) = m.sync("m_int2", &["m_pitch"]).unwrap();
    assert_eq!(base.time, vec![101.0, 102.0, 111.0, 112.0]);
    // Pitch at 102 lies between 101 (0.25) and 111 (0.25); at 112 it is past the last value.
    assert_eq!(cols[0][..3], [0.25, 0.25, 0.25]);
    assert!(cols[0][3].is_nan());
}

#[test]
fn a_carried_list_is_written_to_the_cache_and_a_factored_file_reads_it() {
    let dir = temp_dir("cache");
    let cache = dir.join("cache");
    std::fs::create_dir(&cache).unwrap();
    let w = three_cycles("m_present_time");
    let carried = write(&dir, "a.dbd", &w);
    DbdFile::open(&carried, Some(&cache)).unwrap();
    assert_eq!(std::fs::read_to_string(cache.join("0a1b2c3d.cac")).unwrap(), w.list());
    let mut f = three_cycles("m_present_time");
    f.factored = true;
    let factored = write(&dir, "b.dcd", &f);
    let file = DbdFile::open(&factored, Some(&cache)).unwrap();
    assert_eq!(file.sensors().cycle.len(), 5);
    // A cache folder that does not exist cannot take the list: an error naming the file.
    let nowhere = dir.join("nowhere");
    let e = DbdFile::open(&carried, Some(&nowhere)).unwrap_err();
    let target = nowhere.join("0a1b2c3d.cac");
    assert!(
        e.to_string().starts_with(&format!("{}: cannot write the sensor-list cache file (", target.display())),
        "{e}"
    );
    // Upper-case cache names, as some glider software writes them, are found too.
    let upper = dir.join("upper");
    std::fs::create_dir(&upper).unwrap();
    std::fs::write(upper.join("0A1B2C3D.CAC"), w.list()).unwrap();
    DbdFile::open(&factored, Some(&upper)).unwrap();
    // Mixed case, and the LZ4-compressed cache `.ccc` of newer gliders (in any case).
    for name in ["0a1B2c3D.Cac", "0a1b2c3d.ccc", "0A1B2C3D.CCC"] {
        let d = dir.join(format!("case-{name}"));
        std::fs::create_dir(&d).unwrap();
        let text = if name.to_ascii_lowercase().ends_with(".ccc") {
            compress(w.list().as_bytes(), 64)
        } else {
            w.list().into_bytes()
        };
        std::fs::write(d.join(name), text).unwrap();
        let file = DbdFile::open(&factored, Some(&d)).unwrap();
        assert_eq!(file.sensors().cycle.len(), 5, "{name}");
    }
    // A compressed cache cut short is an error naming it.
    let d = dir.join("cut-ccc");
    std::fs::create_dir(&d).unwrap();
    let c = compress(w.list().as_bytes(), 64);
    std::fs::write(d.join("0a1b2c3d.ccc"), &c[..c.len() - 3]).unwrap();
    let e = DbdFile::open(&factored, Some(&d)).unwrap_err().to_string();
    assert!(e.contains("0a1b2c3d.ccc") && e.contains("the compressed cache file"), "{e}");
}

#[test]
fn a_missing_cache_file_names_the_crc_and_the_folder() {
    let dir = temp_dir("missing");
    let mut w = three_cycles("m_present_time");
    w.factored = true;
    let p = write(&dir, "a.dbd", &w);
    let e = DbdFile::open(&p, Some(&dir)).unwrap_err();
    assert_eq!(
        e.to_string(),
        format!(
            "{}: the sensor list is factored out and its cache file 0a1b2c3d.cac is not in {} (give the folder holding the glider's cache files)",
            p.display(),
            dir.display()
        )
    );
    let e = DbdFile::open(&p, None).unwrap_err();
    assert_eq!(
        e.to_string(),
        format!(
            "{}: the sensor list is factored out (sensor_list_crc 0a1b2c3d) and no cache folder was given",
            p.display()
        )
    );
}

/// Offset of data cycle `k` in a file of `three_cycles` (5 sensors: 2 state bytes).
fn cycle_offset(bytes: &[u8], k: usize) -> usize {
    let start = bytes.windows(2).position(|w| w == b"sa").unwrap() + 16;
    let mut pos = start;
    let sizes = [8usize, 4, 1, 2, 8];
    for _ in 0..k {
        let st = [bytes[pos + 1], bytes[pos + 2]];
        let mut n = 3;
        for (i, size) in sizes.iter().enumerate() {
            if (st[i / 4] >> (6 - 2 * (i % 4))) & 3 == 2 {
                n += size;
            }
        }
        pos += n;
    }
    pos
}

/// Whole data cycles in the first bytes of a plain file of `three_cycles`' sensors.
fn cycles_in(prefix: &[u8]) -> usize {
    let sizes = [8usize, 4, 1, 2, 8];
    let mut pos = prefix.windows(2).position(|w| w == b"sa").unwrap() + 16;
    let mut n = 0;
    while pos + 3 <= prefix.len() && prefix[pos] == b'd' {
        let st = [prefix[pos + 1], prefix[pos + 2]];
        let mut len = 3;
        for (i, size) in sizes.iter().enumerate() {
            if (st[i / 4] >> (6 - 2 * (i % 4))) & 3 == 2 {
                len += size;
            }
        }
        if pos + len > prefix.len() {
            break;
        }
        pos += len;
        n += 1;
    }
    n
}

/// Every cycle's values of the sensors, the initial cycle included.
fn cycles_of(p: &Path) -> Vec<Vec<f64>> {
    let f = DbdFile::open(p, None).unwrap();
    let mut out = Vec::new();
    f.scan(&["m_pitch", "m_int1", "m_int2", "m_lat"], true, |v, _| {
        out.push(v.to_vec());
        Ok(())
    })
    .unwrap();
    out
}

/// Nan-aware equality of cycle values.
fn same(a: &[Vec<f64>], b: &[Vec<f64>]) -> bool {
    a.len() == b.len()
        && a.iter().zip(b).all(|(x, y)| x.iter().zip(y).all(|(u, v)| u == v || (u.is_nan() && v.is_nan())))
}

#[test]
fn a_partial_file_is_read_to_its_last_whole_cycle() {
    let dir = temp_dir("truncated");
    let w = three_cycles("m_present_time");
    let full = w.bytes("dbd");
    let whole = dir.join("whole.dbd");
    std::fs::write(&whole, &full).unwrap();
    let all = cycles_of(&whole);
    assert_eq!(all.len(), 3);
    assert_eq!(DbdFile::open(&whole, None).unwrap().warning().unwrap(), None);
    let p = dir.join("a.dbd");
    // Cycle 2 writes m_present_time (8), m_int1 (1), m_int2 (2), m_lat (8); cut inside m_lat:
    // cycles 0 and 1 are read, and the file says where it was cut.
    std::fs::write(&p, &full[..full.len() - 4]).unwrap();
    let c2 = cycle_offset(&full, 2);
    let f = DbdFile::open(&p, None).unwrap();
    assert_eq!(f.ending().unwrap().cycles(), 2);
    assert_eq!(
        f.warning().unwrap().unwrap(),
        format!(
            "{}: cut at byte {c2} inside data cycle 2 (missing the 8-byte value of m_lat at byte {}): its 2 whole \
             data cycles are read",
            p.display(),
            c2 + 3 + 8 + 1 + 2
        )
    );
    assert!(same(&cycles_of(&p), &all[..2]));
    let mut m = Mission::open(std::slice::from_ref(&p), opts(None)).unwrap();
    assert_eq!(m.warnings(), vec![f.warning().unwrap().unwrap()]);
    assert_eq!(m.series(&["m_pitch"]).unwrap()[0].value, vec![0.25]);
    // Cut after the last whole cycle: the end tag is missing, every cycle is read.
    std::fs::write(&p, &full[..full.len() - 1]).unwrap();
    let f = DbdFile::open(&p, None).unwrap();
    assert_eq!(
        f.warning().unwrap().unwrap(),
        format!(
            "{}: ends at byte {} after 3 whole data cycles without the end tag `X`: all 3 are read",
            p.display(),
            full.len() - 1
        )
    );
    assert!(same(&cycles_of(&p), &all));
    assert_eq!(f.time_span(false).unwrap(), (Some((101.0, 102.0)), 2));
    // Cut inside the header is still an error.
    let header_end = full.windows(2).position(|w| w == b"sa").unwrap();
    std::fs::write(&p, &full[..header_end / 2]).unwrap();
    assert!(DbdFile::open(&p, None).is_err());
}

#[test]
fn a_corrupt_tag_names_the_byte_and_bad_files_can_be_skipped() {
    let dir = temp_dir("corrupt");
    let w = three_cycles("m_present_time");
    let mut bytes = w.bytes("dbd");
    let c1 = cycle_offset(&bytes, 1);
    bytes[c1] = b'q';
    let bad = dir.join("bad.dbd");
    std::fs::write(&bad, &bytes).unwrap();
    let mut good_w = three_cycles("m_present_time");
    good_w.segment = "unit-2026-001-0-1".into();
    let good = write(&dir, "good.dbd", &good_w);
    let files = vec![bad.clone(), good];
    let e = Mission::open(&files, opts(None)).unwrap().series(&["m_pitch"]).unwrap_err();
    assert_eq!(
        e.to_string(),
        format!(
            "{}: corrupt at byte {c1}: expected a data-cycle tag `d` or the end tag `X`, found 0x71 (data cycle 1)",
            bad.display()
        )
    );
    let o = ReadOptions { skip_bad_files: true, ..ReadOptions::default() };
    let mut m = Mission::open(&files, o).unwrap();
    let s = m.series(&["m_pitch"]).unwrap();
    assert_eq!(s[0].value, vec![0.25]);
    assert_eq!(m.skipped().len(), 1);
    assert!(matches!(m.skipped()[0], DbdError::Corrupt { offset, .. } if offset == c1));
    assert_eq!(m.files().len(), 1);
}

#[test]
fn a_compressed_file_cut_in_its_last_block_keeps_the_blocks_before() {
    let dir = temp_dir("lz4");
    // Enough cycles for the data to span several 300-byte blocks.
    let mut w = three_cycles("m_present_time");
    for k in 0..60 {
        let t = 103.0 + k as f64;
        w = w.cycle(vec![Some(t), Some(0.01 * k as f64), Some(1.0), None, Some(5445.5 + k as f64)]);
    }
    let plain = w.bytes("dbd");
    let bytes = compress(&plain, 300);
    let whole = dir.join("whole.dcd");
    std::fs::write(&whole, &bytes).unwrap();
    let all = cycles_of(&whole);
    let p = dir.join("a.dcd");
    std::fs::write(&p, &bytes[..bytes.len() - 5]).unwrap();
    let last = {
        let mut pos = 0;
        let mut last = 0;
        while pos < bytes.len() {
            last = pos;
            pos += 2 + u16::from_be_bytes([bytes[pos], bytes[pos + 1]]) as usize;
        }
        last
    };
    let size = u16::from_be_bytes([bytes[last], bytes[last + 1]]) as usize;
    let f = DbdFile::open(&p, None).unwrap();
    let w = f.warning().unwrap().unwrap();
    assert!(
        w.starts_with(&format!(
            "{}: its last LZ4 block is cut at byte {last} of the compressed file ({} of its {size} bytes); ",
            p.display(),
            size - 5
        )),
        "{w}"
    );
    // The blocks before hold the first 300 k bytes of the plain file: the whole cycles within
    // them are read, and the next one is cut.
    let mut blocks = 0;
    let mut pos = 0;
    while pos < last {
        pos += 2 + u16::from_be_bytes([bytes[pos], bytes[pos + 1]]) as usize;
        blocks += 1;
    }
    let kept = cycles_of(&p);
    assert!(kept.len() > 3 && kept.len() < all.len(), "{} of {} cycles", kept.len(), all.len());
    assert_eq!(kept.len(), f.ending().unwrap().cycles());
    assert!(same(&kept, &all[..kept.len()]));
    assert!(f.ending().unwrap().cycles() == cycles_in(&plain[..300 * blocks]), "every whole cycle of the kept blocks");
}

#[test]
fn an_unknown_extension_and_an_unknown_sensor_are_errors() {
    let dir = temp_dir("unknown");
    let p = dir.join("a.txt");
    std::fs::write(&p, b"x").unwrap();
    let e = DbdFile::open(&p, None).unwrap_err();
    assert!(e.to_string().ends_with("not a Slocum binary file (the extension must be one of dbd, ebd, sbd, tbd, mbd, nbd or the compressed dcd, ecd, scd, tcd, mcd, ncd)"));
    let q = write(&dir, "a.dbd", &three_cycles("m_present_time"));
    let e = Mission::open(&[q], opts(None)).unwrap().series(&["m_nothing"]).unwrap_err();
    assert_eq!(e.to_string(), "sensor m_nothing is in none of the files read");
    // A science file whose list lacks the science clock.
    let r = write(&dir, "a.ebd", &three_cycles("m_present_time"));
    let e = Mission::open(std::slice::from_ref(&r), opts(None)).unwrap().series(&["m_pitch"]).unwrap_err();
    assert_eq!(
        e.to_string(),
        format!(
            "{}: the file does not write its clock sci_m_present_time, so its data cycles have no time",
            r.display()
        )
    );
}

proptest! {
    /// Any values of every size, both byte orders, compressed or not, read back as written
    /// (1- and 2-byte sensors hold integers, 4-byte ones the value rounded to f32).
    #[test]
    fn values_round_trip(
        rows in proptest::collection::vec((-1e6f64..1e6, -128i32..128, -32768i32..32768, -1e30f64..1e30), 2..40),
        little in any::<bool>(),
        compressed in any::<bool>(),
    ) {
        let dir = temp_dir("prop");
        let mut w = Writer::new(vec![("m_present_time", "timestamp", 8), ("a", "x", 4), ("b", "x", 1), ("c", "x", 2), ("d", "x", 8)]);
        w.little_endian = little;
        for (k, (a, b, c, d)) in rows.iter().enumerate() {
            w = w.cycle(vec![Some(k as f64), Some(*a), Some(f64::from(*b)), Some(f64::from(*c)), Some(*d)]);
        }
        let p = write(&dir, if compressed { "p.dcd" } else { "p.dbd" }, &w);
        let o = ReadOptions { keep_initial_cycle: true, ..ReadOptions::default() };
        let s = Mission::open(&[p], o).unwrap().series(&["a", "b", "c", "d"]).unwrap();
        for (k, (a, b, c, d)) in rows.iter().enumerate() {
            // A value equal to the previous one is written as state 1 and still read.
            prop_assert_eq!(s[0].value[k], f64::from(*a as f32));
            prop_assert_eq!(s[1].value[k], f64::from(*b));
            prop_assert_eq!(s[2].value[k], f64::from(*c));
            prop_assert_eq!(s[3].value[k], *d);
            prop_assert_eq!(s[0].time[k], k as f64);
        }
    }

    /// Any prefix of a file (a glider that stopped writing anywhere): an error while its
    /// header, sensor list or known-bytes cycle is incomplete; past them, exactly the whole
    /// file's first cycles, as many as the prefix holds whole (compressed: as the whole blocks
    /// hold), and a warning unless the prefix is the whole file.
    #[test]
    fn every_prefix_reads_its_whole_cycles(cut in 0.0f64..=1.0, compressed in any::<bool>()) {
        let dir = temp_dir("prefix");
        let mut w = three_cycles("m_present_time");
        for k in 0..40 {
            w = w.cycle(vec![Some(103.0 + k as f64), Some(0.01 * k as f64), None, Some(k as f64), Some(5445.5)]);
        }
        let plain = w.bytes("dbd");
        let bytes = if compressed { compress(&plain, 300) } else { plain.clone() };
        let whole = dir.join(if compressed { "whole.dcd" } else { "whole.dbd" });
        std::fs::write(&whole, &bytes).unwrap();
        let all = cycles_of(&whole);
        let n = (cut * bytes.len() as f64).round() as usize;
        let p = dir.join(if compressed { "p.dcd" } else { "p.dbd" });
        std::fs::write(&p, &bytes[..n]).unwrap();
        let data_start = plain.windows(2).position(|w| w == b"sa").unwrap() + 16;
        match DbdFile::open(&p, None) {
            Err(_) => {
                // Only before the first data cycle.
                let kept_plain = if compressed { kept_blocks(&bytes[..n]).min(plain.len()) } else { n };
                prop_assert!(kept_plain < data_start, "{n} of {} bytes refused", bytes.len());
            }
            Ok(f) => {
                let kept = cycles_of(&p);
                let held = if compressed {
                    cycles_in(&plain[..kept_blocks(&bytes[..n]).min(plain.len())])
                } else {
                    cycles_in(&plain[..n])
                };
                prop_assert_eq!(kept.len(), held);
                prop_assert!(same(&kept, &all[..held]));
                prop_assert_eq!(f.warning().unwrap().is_none(), n == bytes.len());
            }
        }
    }
}

/// Plain bytes held by the whole LZ4 blocks of a compressed prefix (blocks of 300 bytes).
fn kept_blocks(prefix: &[u8]) -> usize {
    let mut pos = 0;
    let mut blocks = 0;
    while pos + 2 <= prefix.len() {
        let next = pos + 2 + u16::from_be_bytes([prefix[pos], prefix[pos + 1]]) as usize;
        if next > prefix.len() {
            break;
        }
        pos = next;
        blocks += 1;
    }
    300 * blocks
}

/// A file of another format version is refused (its cycles may be laid out otherwise), and a
/// compressed file cut before its header's end says so (dbdreader's test data hold both).
#[test]
fn another_encoding_and_a_header_cut_in_its_first_block_are_named() {
    let dir = temp_dir("encoding");
    let text = three_cycles("m_present_time").bytes("dbd");
    let key = b"encoding_ver:    5";
    let at = text.windows(key.len()).position(|w| w == key).unwrap() + key.len() - 1;
    let mut bytes = text.clone();
    bytes[at] = b'6';
    let p = dir.join("v6.dbd");
    std::fs::write(&p, &bytes).unwrap();
    let e = DbdFile::open(&p, None).unwrap_err().to_string();
    assert_eq!(
        e,
        format!(
            "{}: header line 2: encoding_ver 6: only version 5 of the format is known (dbd_file_format.txt)",
            p.display()
        )
    );
    let z = compress(&text, 4096);
    let p = dir.join("cut.dcd");
    std::fs::write(&p, &z[..z.len().min(100)]).unwrap();
    let e = DbdFile::open(&p, None).unwrap_err().to_string();
    assert!(e.contains("its last LZ4 block is cut at byte 0") && e.contains("do not hold the whole header"), "{e}");
}

/// A read tells its progress after each file: (0, n), (1, n), ... (n, n) for the n files that
/// are the source of a requested sensor.
#[test]
fn a_read_tells_its_progress_file_by_file() {
    let dir = temp_dir("progress");
    let mut files = Vec::new();
    for k in 0..3 {
        let mut w = three_cycles("m_present_time");
        w.segment = format!("unit-2026-001-0-{k}");
        files.push(write(&dir, &format!("f{k}.dbd"), &w));
    }
    let seen = std::sync::Arc::new(std::sync::Mutex::new(Vec::new()));
    let log = seen.clone();
    let mut m = Mission::open(&files, opts(None)).unwrap();
    m.set_progress(Box::new(move |done, total| log.lock().unwrap().push((done, total))));
    m.series(&["m_pitch"]).unwrap();
    assert_eq!(*seen.lock().unwrap(), vec![(0, 3), (1, 3), (2, 3), (3, 3)]);
}
