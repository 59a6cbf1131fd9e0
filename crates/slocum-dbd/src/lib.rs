//! Reader of the Slocum glider's binary data files.
//!
//! A clean-room implementation of the format as the vendor's specification
//! (`dbd_file_format.txt`, Dinkum Software) describes it, with the defaults users know from
//! the community reader dbdreader (L. Merckelbach):
//!
//! - every kind: `.dbd`/`.sbd`/`.mbd` (flight computer), `.ebd`/`.tbd`/`.nbd` (science
//!   computer) and their LZ4-compressed forms `.dcd`/`.scd`/`.mcd`/`.ecd`/`.tcd`/`.ncd`;
//! - sensor lists in the file or factored out into `<sensor_list_crc>.cac` in a cache folder
//!   (found in lower or upper case; written there when a file carries its list);
//! - the first data cycle of each file (every sensor's initial value) skipped unless asked;
//! - NMEA positions (`dddmm.mmmm`) converted to decimal degrees, placeholders dropped;
//! - many files merged in time order, each sensor from the computer that logs it.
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
pub mod interp;
pub mod lz4;
pub mod mission;
pub mod nmea;
pub mod sensors;

pub use decode::{ByteOrder, State};
pub use error::{DbdError, Result};
pub use file::{Computer, DbdFile, FileKind, files_in};
pub use header::Header;
pub use interp::{Outside, interpolate};
pub use mission::{Entry, Mission, ReadOptions, Rows, Segment, Series};
pub use sensors::{Sensor, SensorList};
