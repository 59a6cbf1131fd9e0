//! The compressed kinds (`.dcd`, `.ecd`, `.scd`, `.tcd`, `.mcd`, `.ncd`): the whole file
//! as a sequence of LZ4 blocks, each preceded by its compressed size as a big-endian 16-bit
//! integer; the blocks' contents joined are the uncompressed file.
use crate::error::{DbdError, Result};
use std::path::Path;

/// Largest uncompressed block accepted `[bytes]` (the glider writes blocks of a few KiB).
const MAX_BLOCK: usize = 1 << 20;

/// The uncompressed contents of a compressed file, and a note when its last block is cut (the
/// blocks before it are kept: the data cycles they hold are read). Offsets in errors and notes
/// are offsets in the compressed file; a block that does not decompress is an error.
pub fn decompress(path: &Path, bytes: &[u8]) -> Result<(Vec<u8>, Option<String>)> {
    let mut out: Vec<u8> = Vec::with_capacity(bytes.len() * 4);
    let mut scratch = vec![0u8; 1 << 16];
    let mut pos = 0usize;
    while pos < bytes.len() {
        if pos + 2 > bytes.len() {
            return Ok((
                out,
                Some(format!("its last LZ4 block is cut at byte {pos} of the compressed file (1 byte of its size)")),
            ));
        }
        let size = u16::from_be_bytes([bytes[pos], bytes[pos + 1]]) as usize;
        let start = pos + 2;
        if start + size > bytes.len() {
            let have = bytes.len() - start;
            return Ok((
                out,
                Some(format!(
                    "its last LZ4 block is cut at byte {pos} of the compressed file ({have} of its {size} bytes)"
                )),
            ));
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
    Ok((out, None))
}
