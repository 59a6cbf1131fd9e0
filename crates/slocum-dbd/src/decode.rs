//! The binary part of a file: the known-bytes cycle (`s`, `a`, the 16-bit integer 0x1234,
//! the float 123.456 and the double 123456789.12345, which fix the byte order and check the
//! float formats), then data cycles, each the tag `d`, two state bits per sensor (0 not
//! updated, 1 updated with the same value, 2 new value, first sensor in the high bits) and
//! the new values in cycle order, and at the end the tag `X`.
use crate::error::{DbdError, Result};
use crate::sensors::SensorList;
use crate::window::Window;
use std::path::Path;

/// Byte order of the multi-byte values, fixed by the known-bytes cycle.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ByteOrder {
    /// Most significant byte first (the Slocum flight and science computers).
    Big,
    /// Least significant byte first.
    Little,
}

/// The per-sensor state of a data cycle.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
pub enum State {
    /// Not updated in this cycle.
    NotUpdated = 0,
    /// Updated with the value it had.
    Same = 1,
    /// A new value, written in the cycle.
    New = 2,
}

/// How the data cycles of a file end.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Ending {
    /// At the end tag `X`, after this many data cycles.
    EndTag {
        /// Whole data cycles.
        cycles: usize,
        /// Bytes after the end tag, ignored (known for uncompressed files; 0 for compressed).
        after: u64,
        /// Offset of the end tag.
        offset: usize,
    },
    /// The file ends after a whole data cycle, without the end tag (real files do: the
    /// glider stopped writing); every cycle is read.
    NoEndTag {
        /// Whole data cycles.
        cycles: usize,
        /// Where the end tag should be (the file's length).
        offset: usize,
    },
    /// The file ends inside a data cycle: the whole cycles before it are read.
    Cut {
        /// Whole data cycles read.
        cycles: usize,
        /// Byte offset of the cut cycle's tag.
        offset: usize,
        /// What the cut cycle is missing.
        what: String,
    },
}

impl Ending {
    /// The whole data cycles read.
    pub fn cycles(&self) -> usize {
        match self {
            Self::EndTag { cycles, .. } | Self::NoEndTag { cycles, .. } | Self::Cut { cycles, .. } => *cycles,
        }
    }

    /// What a user is told about a partial file, or about bytes after the end tag (`None` for
    /// a whole file).
    pub fn warning(&self) -> Option<String> {
        match self {
            Self::EndTag { after: 0, .. } => None,
            Self::EndTag { cycles, after, offset } => Some(format!(
                "{after} bytes follow its end tag `X` at byte {offset} (after {cycles} data cycles): they are ignored"
            )),
            Self::NoEndTag { cycles, offset } => Some(format!(
                "ends at byte {offset} after {cycles} whole data cycles without the end tag `X`: all {cycles} are read"
            )),
            Self::Cut { cycles, offset, what } => Some(format!(
                "cut at byte {offset} inside data cycle {cycles} (missing {what}): its {cycles} whole data cycles are read"
            )),
        }
    }
}

/// Bytes of the known-bytes cycle.
pub const KNOWN_BYTES_LEN: usize = 16;

/// Reads the known-bytes cycle at `pos`; returns the byte order and the offset after it.
pub fn known_bytes(path: &Path, data: &[u8], pos: usize) -> Result<(ByteOrder, usize)> {
    let corrupt = |offset: usize, what: String| DbdError::Corrupt { path: path.to_path_buf(), offset, what };
    if data.len() < pos + KNOWN_BYTES_LEN {
        return Err(DbdError::Truncated {
            path: path.to_path_buf(),
            offset: pos,
            what: format!(
                "the known-bytes cycle needs {KNOWN_BYTES_LEN} bytes, {} left",
                data.len() - pos.min(data.len())
            ),
        });
    }
    let k = &data[pos..pos + KNOWN_BYTES_LEN];
    if k[0] != b's' || k[1] != b'a' {
        return Err(corrupt(pos, format!("expected the known-bytes cycle `sa`, found 0x{:02x} 0x{:02x}", k[0], k[1])));
    }
    let order = match [k[2], k[3]] {
        [0x12, 0x34] => ByteOrder::Big,
        [0x34, 0x12] => ByteOrder::Little,
        [a, b] => return Err(corrupt(pos + 2, format!("the known integer 0x1234 reads 0x{a:02x}{b:02x}"))),
    };
    let f = read_value(&k[4..8], order);
    if f != f64::from(123.456f32) {
        return Err(corrupt(pos + 4, format!("the known float 123.456 reads {f}")));
    }
    let d = read_value(&k[8..16], order);
    if d != 123456789.12345 {
        return Err(corrupt(pos + 8, format!("the known double 123456789.12345 reads {d}")));
    }
    Ok((order, pos + KNOWN_BYTES_LEN))
}

/// One value of 1, 2, 4 or 8 bytes (signed integers for 1 and 2, IEEE floats for 4 and 8).
#[inline]
pub fn read_value(b: &[u8], order: ByteOrder) -> f64 {
    match (b.len(), order) {
        (1, _) => f64::from(b[0] as i8),
        (2, ByteOrder::Big) => f64::from(i16::from_be_bytes([b[0], b[1]])),
        (2, ByteOrder::Little) => f64::from(i16::from_le_bytes([b[0], b[1]])),
        (4, ByteOrder::Big) => f64::from(f32::from_be_bytes([b[0], b[1], b[2], b[3]])),
        (4, ByteOrder::Little) => f64::from(f32::from_le_bytes([b[0], b[1], b[2], b[3]])),
        (8, ByteOrder::Big) => f64::from_be_bytes(b.try_into().expect("8 bytes")),
        (8, ByteOrder::Little) => f64::from_le_bytes(b.try_into().expect("8 bytes")),
        (n, _) => unreachable!("value size {n} is checked when the sensor list is read"),
    }
}

/// Walks the data cycles, keeping the values of the requested sensors, and returns how they
/// end: at the end tag, or (a partial file) after the last whole cycle.
///
/// `slots[k]` is the slot of the k-th sensor of the cycle (`usize::MAX`: not requested).
/// After each whole cycle `visit(cycle_number, values, states)` sees, per slot, the sensor's
/// latest value (NaN before its first) and its state in that cycle; a cycle the file ends
/// inside is not visited. A byte that is neither a cycle tag nor the end tag, and an undefined
/// state, are errors.
pub fn scan(
    path: &Path,
    data: &mut Window,
    start: usize,
    order: ByteOrder,
    list: &SensorList,
    slots: &[usize],
    n_slots: usize,
    mut visit: impl FnMut(usize, &[f64], &[State]) -> Result<()>,
) -> Result<Ending> {
    let sizes: Vec<usize> = list.cycle.iter().map(|&i| list.sensors[i].bytes).collect();
    let n = sizes.len();
    let state_bytes = n.div_ceil(4);
    let mut values = vec![f64::NAN; n_slots];
    let mut states = vec![State::NotUpdated; n_slots];
    let mut state_bits = vec![0u8; state_bytes];
    let mut pos = start;
    for cycle in 0usize.. {
        data.release(pos);
        let Some(tag) = data.byte(pos)? else {
            return Ok(Ending::NoEndTag { cycles: cycle, offset: pos });
        };
        match tag {
            b'X' => {
                let after = data.file_len().map_or(0, |len| len.saturating_sub(pos as u64 + 1));
                return Ok(Ending::EndTag { cycles: cycle, after, offset: pos });
            }
            b'd' => {}
            other => {
                return Err(DbdError::Corrupt {
                    path: path.to_path_buf(),
                    offset: pos,
                    what: format!(
                        "expected a data-cycle tag `d` or the end tag `X`, found 0x{other:02x} (data cycle {cycle})"
                    ),
                });
            }
        }
        let cut = |what: String| Ending::Cut { cycles: cycle, offset: pos, what };
        let state_start = pos + 1;
        let mut cursor = state_start + state_bytes;
        if !data.ensure(cursor)? {
            return Ok(cut(format!("its {state_bytes} state bytes")));
        }
        state_bits.copy_from_slice(data.get(state_start, cursor));
        states.fill(State::NotUpdated);
        for (j, &byte) in state_bits.iter().enumerate() {
            if byte == 0 {
                continue;
            }
            for q in 0..4 {
                let k = 4 * j + q;
                let s = (byte >> (6 - 2 * q)) & 3;
                if s == 0 || k >= n {
                    continue;
                }
                let slot = slots[k];
                match s {
                    1 => {
                        if slot != usize::MAX {
                            states[slot] = State::Same;
                        }
                    }
                    2 => {
                        let size = sizes[k];
                        if !data.ensure(cursor + size)? {
                            return Ok(cut(format!(
                                "the {size}-byte value of {} at byte {cursor}",
                                list.sensors[list.cycle[k]].name
                            )));
                        }
                        if slot != usize::MAX {
                            values[slot] = read_value(data.get(cursor, cursor + size), order);
                            states[slot] = State::New;
                        }
                        cursor += size;
                    }
                    _ => {
                        return Err(DbdError::Corrupt {
                            path: path.to_path_buf(),
                            offset: state_start + j,
                            what: format!(
                                "state 3 (undefined) for sensor {} in data cycle {cycle}",
                                list.sensors[list.cycle[k]].name
                            ),
                        });
                    }
                }
            }
        }
        visit(cycle, &values, &states)?;
        pos = cursor;
    }
    unreachable!("the loop ends at the end tag or an error")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_bytes_fix_the_byte_order() {
        let mut k = vec![b's', b'a', 0x12, 0x34];
        k.extend(123.456f32.to_be_bytes());
        k.extend(123456789.12345f64.to_be_bytes());
        assert_eq!(known_bytes(Path::new("f"), &k, 0).unwrap(), (ByteOrder::Big, 16));
        let mut l = vec![b's', b'a', 0x34, 0x12];
        l.extend(123.456f32.to_le_bytes());
        l.extend(123456789.12345f64.to_le_bytes());
        assert_eq!(known_bytes(Path::new("f"), &l, 0).unwrap(), (ByteOrder::Little, 16));
        l[5] ^= 1;
        let e = known_bytes(Path::new("f"), &l, 0).unwrap_err();
        assert!(e.to_string().starts_with("f: corrupt at byte 4: the known float 123.456 reads"), "{e}");
    }

    #[test]
    fn values_of_each_size() {
        assert_eq!(read_value(&[0xff], ByteOrder::Big), -1.0);
        assert_eq!(read_value(&[0xff, 0xfe], ByteOrder::Big), -2.0);
        assert_eq!(read_value(&[0xfe, 0xff], ByteOrder::Little), -2.0);
        assert_eq!(read_value(&1.5f32.to_be_bytes(), ByteOrder::Big), 1.5);
        assert_eq!(read_value(&(-2.25f64).to_le_bytes(), ByteOrder::Little), -2.25);
    }
}
