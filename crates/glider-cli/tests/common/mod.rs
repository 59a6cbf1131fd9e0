//! What several test files of the command line share.
use std::path::Path;

/// The comet raw files (flight and science, sorted) and their cache folder.
pub fn comet_dbd() -> (Vec<String>, String) {
    let dbd = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/comet-2016-174/dbd");
    let mut files: Vec<String> = std::fs::read_dir(&dbd)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "dbd" || x == "ebd"))
        .map(|p| p.display().to_string())
        .collect();
    files.sort();
    (files, dbd.join("cache").display().to_string())
}
