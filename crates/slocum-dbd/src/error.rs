//! The reader's errors: each names the file and, for a bad byte stream, the byte offset (in
//! the decompressed stream for the LZ4-compressed kinds).
use std::path::PathBuf;

/// Everything that can go wrong reading Slocum binary files.
#[derive(Debug, thiserror::Error)]
pub enum DbdError {
    /// The file (or a cache file) cannot be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// What the system said.
        source: std::io::Error,
    },
    /// The file name's extension is none of the Slocum kinds.
    #[error(
        "{}: not a Slocum binary file (the extension must be one of dbd, ebd, sbd, tbd, mbd, nbd or the compressed dcd, ecd, scd, tcd, mcd, ncd)",
        path.display()
    )]
    UnknownKind {
        /// The file.
        path: PathBuf,
    },
    /// The ASCII header is malformed.
    #[error("{}: header line {line}: {message}", path.display())]
    Header {
        /// The file.
        path: PathBuf,
        /// Line number in the header, from 1.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// A sensor-list line (in the file or in a cache file) is malformed.
    #[error("{}: sensor list line {line}: {message}", path.display())]
    SensorList {
        /// The file holding the list (the data file or the cache file).
        path: PathBuf,
        /// Line number in that list, from 1.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// The sensor list a file carries cannot be written to the cache folder.
    #[error("{}: cannot write the sensor-list cache file ({source})", path.display())]
    CacheWrite {
        /// The cache file.
        path: PathBuf,
        /// What the system said.
        source: std::io::Error,
    },
    /// The file's sensor list is factored out and its cache file is not in the folder.
    #[error(
        "{}: the sensor list is factored out and its cache file {crc}.cac is not in {} (give the folder holding the glider's cache files)",
        path.display(), dir.display()
    )]
    MissingCache {
        /// The data file.
        path: PathBuf,
        /// The sensor list's CRC as the header gives it.
        crc: String,
        /// The folder searched.
        dir: PathBuf,
    },
    /// The file's sensor list is factored out and no cache folder was given.
    #[error(
        "{}: the sensor list is factored out (sensor_list_crc {crc}) and no cache folder was given",
        path.display()
    )]
    NoCacheDir {
        /// The data file.
        path: PathBuf,
        /// The sensor list's CRC.
        crc: String,
    },
    /// The file ends before a complete structure.
    #[error("{}: truncated at byte {offset}: {what}", path.display())]
    Truncated {
        /// The file.
        path: PathBuf,
        /// Offset where the incomplete structure starts (decompressed stream).
        offset: usize,
        /// Which structure.
        what: String,
    },
    /// A byte that the format does not allow.
    #[error("{}: corrupt at byte {offset}: {what}", path.display())]
    Corrupt {
        /// The file.
        path: PathBuf,
        /// Offset of the bad byte (decompressed stream, except for LZ4 block errors).
        offset: usize,
        /// What was expected and found.
        what: String,
    },
    /// The file does not write its computer's clock, so its cycles have no time.
    #[error("{}: the file does not write its clock {sensor}, so its data cycles have no time", path.display())]
    NoClock {
        /// The file.
        path: PathBuf,
        /// The clock sensor (`m_present_time` or `sci_m_present_time`).
        sensor: &'static str,
    },
    /// A requested sensor is in none of the files.
    #[error("sensor {name} is in none of the files read")]
    UnknownSensor {
        /// The sensor's name.
        name: String,
    },
    /// No file to read.
    #[error("no file to read")]
    NoFiles,
}

/// Result with [`DbdError`].
pub type Result<T> = std::result::Result<T, DbdError>;

impl DbdError {
    /// An I/O error of `path`.
    pub(crate) fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Self::Io { path: path.into(), source }
    }
}
