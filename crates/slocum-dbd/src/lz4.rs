//! The compressed kinds (`.dcd`, `.ecd`, `.scd`, `.tcd`, `.mcd`, `.ncd`): the whole file
//! as a sequence of LZ4 blocks, each preceded by its compressed size as a big-endian 16-bit
//! integer; the blocks' contents joined are the uncompressed file.
use crate::error::{DbdError, Result};
use std::path::Path;

/// Largest uncompressed block accepted `[bytes]` (the glider writes blocks of a few KiB).
const MAX_BLOCK: usize = 1 << 20;

/// The uncompressed contents of a compressed file. Offsets in errors are offsets in the
/// compressed file.
pub fn decompress(path: &Path, bytes: &[u8]) -> Result<Vec<u8>> {
    let mut out: Vec<u8> = Vec::with_capacity(bytes.len() * 4);
    let mut scratch = vec![0u8; 1 << 16];
    let mut pos = 0usize;
    while pos < bytes.len() {
        if pos + 2 > bytes.len() {
            return Err(DbdError::Truncated {
                path: path.to_path_buf(),
                offset: pos,
                what: "an LZ4 block size needs 2 bytes".into(),
            });
        }
        let size = u16::from_be_bytes([bytes[pos], bytes[pos + 1]]) as usize;
        let start = pos + 2;
        if start + size > bytes.len() {
            return Err(DbdError::Truncated {
                path: path.to_path_buf(),
                offset: pos,
                what: format!("the LZ4 block of {size} bytes has only {} (compressed file)", bytes.len() - start),
            });
        }
        let block = &bytes[start..start + size];
        loop {
            match lz4_flex::block::decompress_into(block, &mut scratch) {
                Ok(n) => {
                    out.extend_from_slice(&scratch[..n]);
                    break;
                }
                Err(lz4_flex::block::DecompressError::OutputTooSmall { .. }) if scratch.len() < MAX_BLOCK => {
                    scratch.resize(scratch.len() * 2, 0);
                }
                Err(e) => {
                    return Err(DbdError::Corrupt {
                        path: path.to_path_buf(),
                        offset: pos,
                        what: format!("the LZ4 block of {size} bytes does not decompress ({e}; compressed file)"),
                    });
                }
            }
        }
        pos = start + size;
    }
    Ok(out)
}
