//! What a set of files holds (`glider dbd info`): per file its kind, segment, header facts,
//! whole data cycles, clock span and whether it is partial; the segments; every sensor
//! written, by computer. With the `json` feature, the report's one JSON form.
use crate::Result;
use crate::decode::Ending;
use crate::file::{Computer, DbdFile};
use crate::mission::{Mission, ReadOptions};
use crate::sensors::Sensor;
use std::path::PathBuf;

/// One file.
#[derive(Debug, Clone, PartialEq)]
pub struct FileInfo {
    /// The file.
    pub path: PathBuf,
    /// Its computer.
    pub computer: Computer,
    /// LZ4-compressed.
    pub compressed: bool,
    /// Its segment (`full_filename`).
    pub segment: String,
    /// Its 8.3 name.
    pub the8x3_filename: String,
    /// The mission.
    pub mission: String,
    /// When the glider opened it.
    pub fileopen_time: String,
    /// Its sensor list's CRC.
    pub sensor_list_crc: Option<String>,
    /// Sensors written per cycle.
    pub sensors_per_cycle: usize,
    /// Data cycles passed (the initial one only when kept).
    pub data_cycles: usize,
    /// First and last clock value (s since 1970).
    pub span: Option<(f64, f64)>,
    /// For a partial file, what is read of it.
    pub partial: Option<String>,
    /// How its data cycles end.
    pub ending: Ending,
}

/// One segment's files.
#[derive(Debug, Clone, PartialEq)]
pub struct SegmentInfo {
    /// Segment name.
    pub name: String,
    /// Flight-computer files.
    pub flight: Vec<PathBuf>,
    /// Science-computer files.
    pub science: Vec<PathBuf>,
}

/// The files, segments and sensors of a set of files.
#[derive(Debug, Clone, PartialEq)]
pub struct MissionInfo {
    /// Files read, in order.
    pub files: Vec<FileInfo>,
    /// Segments.
    pub segments: Vec<SegmentInfo>,
    /// Every sensor written, by computer, in list order.
    pub sensors: Vec<(Computer, Sensor)>,
    /// Files left out (with `skip_bad_files`), with why.
    pub skipped: Vec<String>,
    /// Partial files, one line each naming the file.
    pub warnings: Vec<String>,
}

/// The report of `paths`.
pub fn info(paths: &[PathBuf], options: &ReadOptions) -> Result<MissionInfo> {
    let m = Mission::open(paths, options.clone())?;
    let mut skipped: Vec<String> = m.skipped().iter().map(|e| e.to_string()).collect();
    let mut files = Vec::new();
    for f in m.files() {
        let span = DbdFile::open(&f.path, options.cache_dir.as_deref()).and_then(|opened| {
            let (span, cycles) = opened.time_span(options.keep_initial_cycle)?;
            Ok((span, cycles, opened.warning()?, opened.ending()?.clone()))
        });
        match span {
            Ok((span, cycles, partial, ending)) => files.push(FileInfo {
                path: f.path.clone(),
                computer: f.kind.computer,
                compressed: f.kind.compressed,
                segment: f.header.full_filename.clone(),
                the8x3_filename: f.header.the8x3_filename.clone(),
                mission: f.header.mission_name.clone(),
                fileopen_time: f.header.fileopen_time.clone(),
                sensor_list_crc: f.header.sensor_list_crc.clone(),
                sensors_per_cycle: f.header.sensors_per_cycle,
                data_cycles: cycles,
                span,
                partial,
                ending,
            }),
            Err(e) if options.skip_bad_files => skipped.push(e.to_string()),
            Err(e) => return Err(e),
        }
    }
    let mut sensors: Vec<(Computer, Sensor)> = Vec::new();
    for f in m.files() {
        for &i in &f.sensors.cycle {
            let s = &f.sensors.sensors[i];
            if !sensors.iter().any(|(c, t)| *c == f.kind.computer && t.name == s.name) {
                sensors.push((f.kind.computer, s.clone()));
            }
        }
    }
    let path = |i: &usize| m.files()[*i].path.clone();
    let segments = m
        .segments()
        .iter()
        .map(|s| SegmentInfo {
            name: s.name.clone(),
            flight: s.flight.iter().map(path).collect(),
            science: s.science.iter().map(path).collect(),
        })
        .collect();
    let warnings = files.iter().filter_map(|f| f.partial.clone()).collect();
    Ok(MissionInfo { files, segments, sensors, skipped, warnings })
}

/// The computer's name in reports.
pub fn computer_name(c: Computer) -> &'static str {
    match c {
        Computer::Flight => "flight",
        Computer::Science => "science",
    }
}

#[cfg(feature = "json")]
impl MissionInfo {
    /// The JSON report: `files` (file, computer, compressed, segment, the8x3_filename, mission,
    /// fileopen_time, sensor_list_crc, sensors_per_cycle, data_cycles, start_s, end_s,
    /// partial), `segments` (segment, flight, science), `sensors` (name, units, bytes,
    /// computer), `skipped`.
    pub fn to_json(&self) -> serde_json::Value {
        use serde_json::json;
        let files: Vec<_> = self
            .files
            .iter()
            .map(|f| {
                json!({
                    "file": f.path.display().to_string(),
                    "computer": computer_name(f.computer),
                    "compressed": f.compressed,
                    "segment": f.segment,
                    "the8x3_filename": f.the8x3_filename,
                    "mission": f.mission,
                    "fileopen_time": f.fileopen_time,
                    "sensor_list_crc": f.sensor_list_crc,
                    "sensors_per_cycle": f.sensors_per_cycle,
                    "data_cycles": f.data_cycles,
                    "start_s": f.span.map(|s| s.0),
                    "end_s": f.span.map(|s| s.1),
                    "partial": f.partial,
                })
            })
            .collect();
        let names = |v: &[PathBuf]| v.iter().map(|p| p.display().to_string()).collect::<Vec<_>>();
        let segments: Vec<_> = self
            .segments
            .iter()
            .map(|s| json!({"segment": s.name, "flight": names(&s.flight), "science": names(&s.science)}))
            .collect();
        let sensors: Vec<_> = self
            .sensors
            .iter()
            .map(|(c, s)| json!({"name": s.name, "units": s.units, "bytes": s.bytes, "computer": computer_name(*c)}))
            .collect();
        json!({"files": files, "segments": segments, "sensors": sensors, "skipped": self.skipped})
    }
}
