//! The compressed kinds (`.dcd`, `.ecd`, `.scd`, `.tcd`, `.mcd`, `.ncd`): the whole file
//! as a sequence of LZ4 blocks, each preceded by its compressed size as a big-endian 16-bit
//! integer; the blocks' contents joined are the uncompressed file. [`Blocks`] decompresses one
//! block at a time, so a file is read with one block in memory.
use crate::error::{DbdError, Result};
use std::io::Read;
use std::path::{Path, PathBuf};

/// Largest uncompressed block accepted `[bytes]` (the glider writes blocks of a few KiB).
const MAX_BLOCK: usize = 1 << 20;

/// The blocks of a compressed file, decompressed one by one.
pub struct Blocks<R> {
    path: PathBuf,
    input: R,
    /// Offset of the next block in the compressed file.
    pos: usize,
    scratch: Vec<u8>,
    block: Vec<u8>,
    /// A note when the last block is cut (the blocks before it are kept).
    cut: Option<String>,
    done: bool,
}

impl<R: Read> Blocks<R> {
    /// The blocks of the compressed file `path`, read from `input`.
    pub fn new(path: &Path, input: R) -> Self {
        Self {
            path: path.to_path_buf(),
            input,
            pos: 0,
            scratch: vec![0u8; 1 << 16],
            block: Vec::new(),
            cut: None,
            done: false,
        }
    }

    /// Appends the next block's contents to `out`; `false` at the end of the file (or of its
    /// whole blocks: [`Blocks::cut`] then says where it was cut). Offsets in errors and notes
    /// are offsets in the compressed file; a block that does not decompress is an error.
    pub fn next_into(&mut self, out: &mut Vec<u8>) -> Result<bool> {
        if self.done {
            return Ok(false);
        }
        let pos = self.pos;
        let io = |e: std::io::Error| DbdError::io(&self.path, e);
        let mut size = [0u8; 2];
        let got = read_up_to(&mut self.input, &mut size).map_err(io)?;
        if got < 2 {
            self.done = true;
            if got == 1 {
                self.cut = Some(format!(
                    "its last LZ4 block is cut at byte {pos} of the compressed file (1 byte of its size)"
                ));
            }
            return Ok(false);
        }
        let size = u16::from_be_bytes(size) as usize;
        self.block.resize(size, 0);
        let have = read_up_to(&mut self.input, &mut self.block).map_err(|e| DbdError::io(&self.path, e))?;
        if have < size {
            self.done = true;
            self.cut = Some(format!(
                "its last LZ4 block is cut at byte {pos} of the compressed file ({have} of its {size} bytes)"
            ));
            return Ok(false);
        }
        loop {
            match lz4_flex::block::decompress_into(&self.block, &mut self.scratch) {
                Ok(n) => {
                    out.extend_from_slice(&self.scratch[..n]);
                    break;
                }
                Err(lz4_flex::block::DecompressError::OutputTooSmall { .. }) if self.scratch.len() < MAX_BLOCK => {
                    let grown = self.scratch.len() * 2;
                    self.scratch.resize(grown, 0);
                }
                Err(e) => {
                    return Err(DbdError::Corrupt {
                        path: self.path.clone(),
                        offset: pos,
                        what: format!("the LZ4 block of {size} bytes does not decompress ({e}; compressed file)"),
                    });
                }
            }
        }
        self.pos = pos + 2 + size;
        Ok(true)
    }

    /// Where the last block was cut, once the blocks are read to their end.
    pub fn cut(&self) -> Option<&String> {
        self.cut.as_ref()
    }
}

/// Reads into `buf` until it is full or the input ends; returns the bytes read.
pub(crate) fn read_up_to(input: &mut impl Read, buf: &mut [u8]) -> std::io::Result<usize> {
    let mut n = 0;
    while n < buf.len() {
        match input.read(&mut buf[n..]) {
            Ok(0) => break,
            Ok(k) => n += k,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
            Err(e) => return Err(e),
        }
    }
    Ok(n)
}

/// The uncompressed contents of a compressed file held in memory (a sensor-list cache), and a
/// note when its last block is cut.
pub fn decompress(path: &Path, bytes: &[u8]) -> Result<(Vec<u8>, Option<String>)> {
    let mut out: Vec<u8> = Vec::with_capacity(bytes.len() * 4);
    let mut blocks = Blocks::new(path, bytes);
    while blocks.next_into(&mut out)? {}
    Ok((out, blocks.cut().cloned()))
}
