//! Hostile bytes for the Slocum binary reader: seeded mutations of a real `.ebd` file of the
//! comet log (with its sensor-list cache), of the cache's text, and of the same file in the
//! LZ4-compressed form (`.ecd`, built here from the `.ebd`). Each case writes the files to a
//! fresh folder, opens the data file, walks every data cycle of every sensor and its time
//! span, and must end in a result or a one-line error naming the file, within the harness's
//! time limit and without a panic or an abort (an allocation sized by a corrupt count would
//! abort the process).
//!
//! A successful read reports the values as the file stores them: a value whose bits were
//! flipped into a NaN or an infinity is data, not an error (the reader of record, dbdreader,
//! does the same), so successes are checked for structure (every cycle hands over one value
//! and one state per sensor asked for), not for finiteness.
use crate::harness::{budget, mutate_bytes, run_job};
use rand::RngExt;
use slocum_dbd::DbdFile;
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

const EBD: &[u8] = include_bytes!("../../data/comet-2016-174/dbd/comet-2016-174-05-000.ebd");
const CACHE: &[u8] = include_bytes!("../../data/comet-2016-174/dbd/cache/9e3250d8.cac");
const CACHE_NAME: &str = "9e3250d8.cac";

/// The file in the compressed layout: LZ4 blocks of at most 4 KiB of input, each preceded by
/// its compressed size (big-endian u16).
fn compressed(bytes: &[u8]) -> Vec<u8> {
    let mut out = Vec::new();
    for chunk in bytes.chunks(4096) {
        let block = lz4_flex::block::compress(chunk);
        out.extend_from_slice(
            &u16::try_from(block.len()).expect("a 4 KiB chunk compresses below 64 KiB").to_be_bytes(),
        );
        out.extend_from_slice(&block);
    }
    out
}

/// What one case reads: the data file's name and bytes, and the cache's bytes.
#[derive(Clone)]
struct Case {
    name: &'static str,
    data: Vec<u8>,
    cache: Vec<u8>,
}

fn read(case: Case) -> Result<String, String> {
    static N: AtomicUsize = AtomicUsize::new(0);
    let dir: PathBuf = std::env::temp_dir().join(format!(
        "glider-fuzz-dbd-{}-{}",
        std::process::id(),
        N.fetch_add(1, Ordering::Relaxed)
    ));
    let cache_dir = dir.join("cache");
    std::fs::create_dir_all(&cache_dir).map_err(|e| format!("setup: {e}"))?;
    std::fs::write(cache_dir.join(CACHE_NAME), &case.cache).map_err(|e| format!("setup: {e}"))?;
    let path = dir.join(case.name);
    std::fs::write(&path, &case.data).map_err(|e| format!("setup: {e}"))?;
    let out = (|| {
        let f = DbdFile::open(&path, Some(&cache_dir)).map_err(|e| e.to_string())?;
        let names: Vec<String> = f.sensors().sensors.iter().map(|s| s.name.clone()).collect();
        let names: Vec<&str> = names.iter().map(String::as_str).collect();
        let mut cycles = 0usize;
        let mut bad = None;
        f.scan(&names, true, |values, states| {
            cycles += 1;
            if values.len() != names.len() + 1 || states.len() != names.len() + 1 {
                bad = Some((values.len(), states.len()));
            }
            Ok(())
        })
        .map_err(|e| e.to_string())?;
        if let Some((v, s)) = bad {
            panic!("a cycle handed over {v} values and {s} states for {} slots", names.len() + 1);
        }
        let (span, n) = f.time_span(false).map_err(|e| e.to_string())?;
        Ok(format!("{cycles} cycles, {n} after the first, span {span:?}"))
    })();
    let _ = std::fs::remove_dir_all(&dir);
    out
}

#[test]
fn slocum_binary_files() {
    let seeds = [
        Case { name: "comet-2016-174-05-000.ebd", data: EBD.to_vec(), cache: CACHE.to_vec() },
        Case { name: "comet-2016-174-05-000.ecd", data: compressed(EBD), cache: CACHE.to_vec() },
    ];
    for s in &seeds {
        let out = read(s.clone());
        assert!(
            out.as_ref().is_ok_and(|o| o.starts_with(|c: char| c.is_ascii_digit()) && !o.starts_with("0 ")),
            "seed {}: {out:?}",
            s.name
        );
    }
    let (seconds, mut rng) = budget("slocum binary");
    let start = Instant::now();
    let (mut cases, mut refused) = (0usize, 0usize);
    while cases < crate::harness::MAX_CASES && start.elapsed().as_secs_f64() < seconds {
        cases += 1;
        let mut case = seeds[rng.random_range(0..seeds.len())].clone();
        // Mostly the data file; sometimes the cache's sensor list.
        if rng.random_range(0..4) == 0 {
            case.cache = mutate_bytes(&mut rng, case.cache);
        } else {
            case.data = mutate_bytes(&mut rng, case.data);
        }
        let (name, cache_len, data_len) = (case.name, case.cache.len(), case.data.len());
        match run_job(move || read(case)) {
            Err(why) => {
                panic!("fuzz slocum binary case {cases} ({name}, {data_len} data bytes, {cache_len} cache bytes) {why}")
            }
            Ok(Err(message)) => {
                refused += 1;
                assert!(
                    !message.is_empty() && !message.contains('\n') && !message.starts_with("setup"),
                    "fuzz slocum binary case {cases}: message {message:?}"
                )
            }
            Ok(Ok(_)) => {}
        }
    }
    eprintln!("fuzz slocum binary: {cases} cases ({refused} refused) in {:.1} s", start.elapsed().as_secs_f64());
    assert!(cases > 0, "no case ran");
}
