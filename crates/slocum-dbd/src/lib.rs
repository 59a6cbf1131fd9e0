//! Reader of the Slocum glider's binary data files.
//!
//! A clean-room implementation of the format as the vendor's specification
//! (`dbd_file_format.txt`, Dinkum Software) describes it, with the defaults users know from
//! the community reader dbdreader (L. Merckelbach):
//!
//! - every kind: `.dbd`/`.sbd`/`.mbd` (flight computer), `.ebd`/`.tbd`/`.nbd` (science
//!   computer) and their LZ4-compressed forms `.dcd`/`.scd`/`.mcd`/`.ecd`/`.tcd`/`.ncd`;
//! - sensor lists in the file or factored out into `<sensor_list_crc>.cac` in a cache folder
//!   (its name in any case, or LZ4-compressed as `.ccc`; written there when a file carries its
//!   list);
//! - partial files (no end tag, or cut inside a data cycle or a last LZ4 block) read to their
//!   last whole data cycle, with a warning naming the file ([`DbdFile::warning`],
//!   [`Mission::warnings`]);
//! - the first data cycle of each file (every sensor's initial value) skipped unless asked;
//! - NMEA positions (`dddmm.mmmm`) converted to decimal degrees, placeholders dropped;
//! - many files merged in time order, each sensor from the computer that logs it;
//! - [`info()`](fn@info): what a set of files holds (with the `json` feature, its JSON form).
//!
//! ```no_run
//! use slocum_dbd::{Mission, ReadOptions};
//! let opts = ReadOptions { cache_dir: Some("cache".into()), ..ReadOptions::default() };
//! let mut m = Mission::open(&["a.dbd".into(), "a.ebd".into()], opts)?;
//! let s = m.series(&["m_pitch", "sci_water_pressure"])?;
//! println!("{} pitch values from {} s", s[0].value.len(), s[0].time[0]);
//! # Ok::<(), slocum_dbd::DbdError>(())
//! ```
pub mod decode;
pub mod error;
pub mod file;
pub mod header;
pub mod info;
pub mod interp;
pub mod lz4;
pub mod mission;
pub mod nmea;
pub mod sensors;
pub mod window;

pub use decode::{ByteOrder, State};
pub use error::{DbdError, Result};
pub use file::{Computer, DbdFile, FileKind, files_in};
pub use header::Header;
pub use info::{FileInfo, MissionInfo, SegmentInfo, info};
pub use interp::{Outside, interpolate};
pub use mission::{Entry, Mission, Progress, ReadOptions, Rows, Segment, Series};
pub use sensors::{Sensor, SensorList};
