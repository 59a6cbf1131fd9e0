//! The uncompressed bytes of a file, read forward through a window: what has been read and
//! not yet released. The data cycles are decoded as they arrive and released after each one, so
//! a file of any length is read with one chunk (64 KiB, or one LZ4 block) and one cycle in
//! memory, and a file that never ends (`/dev/zero` behind a `.ebd` name) is refused at the
//! header's limit instead of filling the memory.
use crate::error::{DbdError, Result};
use crate::lz4::{Blocks, read_up_to};
use std::fs::File;
use std::io::BufReader;
use std::path::{Path, PathBuf};

/// Bytes read from an uncompressed file at a time.
const CHUNK: usize = 1 << 16;

/// Where the bytes come from.
enum Source {
    Plain(File),
    Lz4(Box<Blocks<BufReader<File>>>),
}

/// A forward window over a file's uncompressed bytes; offsets are from the file's start.
pub struct Window {
    path: PathBuf,
    source: Source,
    /// The bytes from `base` on that have been read.
    buf: Vec<u8>,
    base: usize,
    eof: bool,
    /// The file's length, for an uncompressed regular file.
    len: Option<u64>,
}

impl Window {
    /// Opens `path` at its first byte (`compressed`: a file of LZ4 blocks).
    pub fn open(path: &Path, compressed: bool) -> Result<Self> {
        let file = File::open(path).map_err(|e| DbdError::io(path, e))?;
        let meta = file.metadata().map_err(|e| DbdError::io(path, e))?;
        let len = (meta.is_file() && !compressed).then_some(meta.len());
        let source = if compressed {
            Source::Lz4(Box::new(Blocks::new(path, BufReader::new(file))))
        } else {
            Source::Plain(file)
        };
        Ok(Self { path: path.to_path_buf(), source, buf: Vec::new(), base: 0, eof: false, len })
    }

    /// Reads until the window reaches offset `end` or the file ends; whether it reaches it.
    pub fn ensure(&mut self, end: usize) -> Result<bool> {
        while self.base + self.buf.len() < end && !self.eof {
            let more = match &mut self.source {
                Source::Plain(f) => {
                    let old = self.buf.len();
                    self.buf.resize(old + CHUNK, 0);
                    let n = read_up_to(f, &mut self.buf[old..]).map_err(|e| DbdError::io(&self.path, e))?;
                    self.buf.truncate(old + n);
                    n > 0
                }
                Source::Lz4(blocks) => blocks.next_into(&mut self.buf)?,
            };
            self.eof = !more;
        }
        Ok(self.base + self.buf.len() >= end)
    }

    /// The bytes from offset `start` to `end`, both within the window.
    pub fn get(&self, start: usize, end: usize) -> &[u8] {
        &self.buf[start - self.base..end - self.base]
    }

    /// The byte at `pos`, reading it if needed; `None` after the file's end.
    pub fn byte(&mut self, pos: usize) -> Result<Option<u8>> {
        Ok(if self.ensure(pos + 1)? { Some(self.buf[pos - self.base]) } else { None })
    }

    /// The offset after the last byte read.
    pub fn end(&self) -> usize {
        self.base + self.buf.len()
    }

    /// Whether the file has been read to its end.
    pub fn at_eof(&self) -> bool {
        self.eof
    }

    /// Forgets the bytes before `pos` (at most once a chunk has been consumed, so the copy
    /// stays cheap).
    pub fn release(&mut self, pos: usize) {
        let k = pos.saturating_sub(self.base).min(self.buf.len());
        if k >= CHUNK {
            self.buf.drain(..k);
            self.base += k;
        }
    }

    /// For a compressed file read to its end: where its last block was cut.
    pub fn lz4_cut(&self) -> Option<String> {
        match &self.source {
            Source::Lz4(b) => b.cut().cloned(),
            Source::Plain(_) => None,
        }
    }

    /// The length of an uncompressed regular file.
    pub fn file_len(&self) -> Option<u64> {
        self.len
    }
}
