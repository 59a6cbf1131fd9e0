//! The ASCII header of a Slocum binary file: `key: value` lines, the first naming the format
//! (`dbd_label: DBD(dinkum_binary_data)file`) and the third the number of header lines
//! (`num_ascii_tags`), as the vendor's `dbd_file_format.txt` specifies.
use crate::error::{DbdError, Result};
use std::path::Path;

/// The value of `dbd_label` that every Slocum binary file starts with.
pub const DBD_LABEL: &str = "DBD(dinkum_binary_data)file";

/// The header of one file.
#[derive(Debug, Clone, PartialEq)]
pub struct Header {
    /// Every `key: value` line, in file order.
    pub tags: Vec<(String, String)>,
    /// `encoding_ver`: the format version (5 in current gliders).
    pub encoding_ver: u32,
    /// `full_filename`: the segment name (e.g. `comet-2016-174-5-0`), shared by the flight
    /// and the science file of one segment.
    pub full_filename: String,
    /// `the8x3_filename`: the glider's short name of the segment (e.g. `00990000`).
    pub the8x3_filename: String,
    /// `filename_extension` (e.g. `dbd`).
    pub filename_extension: String,
    /// `mission_name` (e.g. `SUBEX.MI`).
    pub mission_name: String,
    /// `fileopen_time` as written (e.g. `Thu_Jun_23_17:50:39_2016`).
    pub fileopen_time: String,
    /// `total_num_sensors`: sensors the glider knows.
    pub total_num_sensors: usize,
    /// `sensors_per_cycle`: sensors written in each data cycle.
    pub sensors_per_cycle: usize,
    /// `state_bytes_per_cycle`: bytes of 2-bit sensor states at the start of each cycle.
    pub state_bytes_per_cycle: usize,
    /// `sensor_list_crc` (encoding 4 and later): names the sensor list's cache file.
    pub sensor_list_crc: Option<String>,
    /// `sensor_list_factored`: the sensor list is not in the file but in the cache file.
    pub sensor_list_factored: bool,
}

impl Header {
    /// Parses the header at the start of `bytes`; returns it and the offset of the byte after
    /// its last line.
    pub fn parse(path: &Path, bytes: &[u8]) -> Result<(Self, usize)> {
        let mut tags: Vec<(String, String)> = Vec::new();
        let mut pos = 0usize;
        let mut wanted = 3usize; // dbd_label, encoding_ver, num_ascii_tags come first
        let err = |line: usize, message: String| DbdError::Header { path: path.to_path_buf(), line, message };
        while tags.len() < wanted {
            let line_no = tags.len() + 1;
            let end = bytes[pos..].iter().position(|&b| b == b'\n').ok_or_else(|| DbdError::Truncated {
                path: path.to_path_buf(),
                offset: pos,
                what: format!("header line {line_no} of {wanted} has no end"),
            })?;
            let text = std::str::from_utf8(&bytes[pos..pos + end]).map_err(|_| {
                let what = if line_no > 3 {
                    format!(
                        "not text: the header ends after {} of its num_ascii_tags = {wanted} lines (a line is \
                             missing), or this is not a Slocum binary file",
                        line_no - 1
                    )
                } else {
                    "not ASCII text: this is not a Slocum binary file".into()
                };
                err(line_no, what)
            })?;
            // A sensor line where a tag belongs: the header lost a line (the list would be read
            // one line late and blamed for it).
            if line_no > 3 && text.starts_with("s:") {
                return Err(err(
                    line_no,
                    format!(
                        "`{}` is a sensor-list line: the header ends after {} of its num_ascii_tags = {wanted} lines \
                         (a line is missing)",
                        text.trim(),
                        line_no - 1
                    ),
                ));
            }
            let (key, value) =
                text.split_once(':').ok_or_else(|| err(line_no, format!("`{}` is not `key: value`", text.trim())))?;
            let (key, value) = (key.trim().to_string(), value.trim().to_string());
            match line_no {
                1 if key != "dbd_label" || value != DBD_LABEL => {
                    return Err(err(1, format!("expected `dbd_label: {DBD_LABEL}`, found `{}`", text.trim())));
                }
                3 => {
                    if key != "num_ascii_tags" {
                        return Err(err(3, format!("expected num_ascii_tags, found {key}")));
                    }
                    wanted = value
                        .parse::<usize>()
                        .ok()
                        .filter(|&n| (3..=1000).contains(&n))
                        .ok_or_else(|| err(3, format!("num_ascii_tags `{value}` is not a count in 3..=1000")))?;
                }
                _ => {}
            }
            tags.push((key, value));
            pos += end + 1;
        }
        let get = |key: &str| tags.iter().position(|(k, _)| k == key).map(|i| (i + 1, tags[i].1.as_str()));
        let text = |key: &str| get(key).map(|(_, v)| v.to_string()).unwrap_or_default();
        let number = |key: &str, max: usize| -> Result<usize> {
            let (line, v) = get(key).ok_or_else(|| err(tags.len(), format!("the header has no {key}")))?;
            v.parse::<usize>()
                .ok()
                .filter(|&n| n <= max)
                .ok_or_else(|| err(line, format!("{key} `{v}` is not a count in 0..={max}")))
        };
        let header = Header {
            encoding_ver: number("encoding_ver", 1000)? as u32,
            full_filename: text("full_filename"),
            the8x3_filename: text("the8x3_filename"),
            filename_extension: text("filename_extension"),
            mission_name: text("mission_name"),
            fileopen_time: text("fileopen_time"),
            total_num_sensors: number("total_num_sensors", 1 << 20)?,
            sensors_per_cycle: number("sensors_per_cycle", 1 << 20)?,
            state_bytes_per_cycle: number("state_bytes_per_cycle", 1 << 18)?,
            sensor_list_crc: get("sensor_list_crc").map(|(_, v)| v.to_string()),
            sensor_list_factored: match get("sensor_list_factored") {
                None | Some((_, "0")) => false,
                Some((_, "1")) => true,
                Some((line, v)) => return Err(err(line, format!("sensor_list_factored `{v}` is neither 0 nor 1"))),
            },
            tags: tags.clone(),
        };
        // The format of dbd_file_format.txt is version 5; a file of another version may lay out
        // its cycles otherwise (dbdreader refuses it too).
        if header.encoding_ver != 5 {
            let line = get("encoding_ver").map_or(2, |(l, _)| l);
            return Err(err(
                line,
                format!(
                    "encoding_ver {}: only version 5 of the format is known (dbd_file_format.txt)",
                    header.encoding_ver
                ),
            ));
        }
        let needed = header.sensors_per_cycle.div_ceil(4);
        if header.state_bytes_per_cycle != needed {
            let line = get("state_bytes_per_cycle").map_or(0, |(l, _)| l);
            return Err(err(
                line,
                format!(
                    "state_bytes_per_cycle {} does not hold 2 bits for each of the {} sensors per cycle ({needed} bytes)",
                    header.state_bytes_per_cycle, header.sensors_per_cycle
                ),
            ));
        }
        Ok((header, pos))
    }

    /// The value of a header tag.
    pub fn tag(&self, key: &str) -> Option<&str> {
        self.tags.iter().find(|(k, _)| k == key).map(|(_, v)| v.as_str())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = "dbd_label:    DBD(dinkum_binary_data)file\nencoding_ver:    5\nnum_ascii_tags:    6\n\
                        total_num_sensors:    7\nsensors_per_cycle:    5\nstate_bytes_per_cycle:    2\nrest";

    #[test]
    fn parses_keys_and_the_end_offset() {
        let (h, end) = Header::parse(Path::new("x.dbd"), TEXT.as_bytes()).unwrap();
        assert_eq!(h.encoding_ver, 5);
        assert_eq!(h.sensors_per_cycle, 5);
        assert_eq!(&TEXT[end..], "rest");
        assert!(!h.sensor_list_factored);
    }

    /// Reliability round 2, item 5: a header that lost a line was read into the sensor list
    /// (or the binary part), and the list was blamed.
    #[test]
    fn a_header_that_lost_a_line_says_so() {
        let short = TEXT.replace("state_bytes_per_cycle:    2\nrest", "s: T    0    0 4 m_present_time timestamp\n");
        let e = Header::parse(Path::new("x.dbd"), short.as_bytes()).unwrap_err();
        assert_eq!(
            e.to_string(),
            "x.dbd: header line 6: `s: T    0    0 4 m_present_time timestamp` is a sensor-list line: the header ends \
             after 5 of its num_ascii_tags = 6 lines (a line is missing)"
        );
        let mut binary = TEXT.replace("state_bytes_per_cycle:    2\nrest", "").into_bytes();
        binary.extend([b's', b'a', 0x12, 0x34, 0xff, 0xfe, b'\n']);
        let e = Header::parse(Path::new("x.dbd"), &binary).unwrap_err();
        assert_eq!(
            e.to_string(),
            "x.dbd: header line 6: not text: the header ends after 5 of its num_ascii_tags = 6 lines (a line is \
             missing), or this is not a Slocum binary file"
        );
    }

    #[test]
    fn a_missing_count_names_the_key() {
        let text = TEXT.replace("total_num_sensors", "other_key");
        let e = Header::parse(Path::new("x.dbd"), text.as_bytes()).unwrap_err();
        assert_eq!(e.to_string(), "x.dbd: header line 6: the header has no total_num_sensors");
    }

    #[test]
    fn wrong_label_is_an_error_naming_line_1() {
        let e = Header::parse(Path::new("x.dbd"), b"dbd_label: other\n").unwrap_err();
        assert_eq!(
            e.to_string(),
            "x.dbd: header line 1: expected `dbd_label: DBD(dinkum_binary_data)file`, found `dbd_label: other`"
        );
    }

    #[test]
    fn state_bytes_must_fit_the_sensor_count() {
        let text = TEXT.replace("state_bytes_per_cycle:    2", "state_bytes_per_cycle:    3");
        let e = Header::parse(Path::new("x.dbd"), text.as_bytes()).unwrap_err();
        assert!(e.to_string().starts_with("x.dbd: header line 6: state_bytes_per_cycle 3"), "{e}");
    }
}
