//! The size limits of a CSV log, enforced while it streams in: the file at most
//! [`MAX_LOG_BYTES`] (1 GiB, the limit of every text input of the toolkit) and every line at
//! most [`MAX_LINE_BYTES`], so that a wrong path (`/dev/zero`, a binary file, a header of
//! millions of columns) is refused at the limit instead of filling the memory.
use std::io::{self, Read};

/// The largest CSV log read: 1 GiB (five million 200-byte rows).
pub const MAX_LOG_BYTES: u64 = 1 << 30;
/// The longest line of a CSV log: 1 MiB (a header of 50,000 twenty-character sensor names).
pub const MAX_LINE_BYTES: u64 = 1 << 20;

/// A reader that fails with a one-line message once the input or one of its lines passes its
/// limit.
pub(crate) struct Bounded<R> {
    inner: R,
    max_total: u64,
    max_line: u64,
    /// Bytes read so far.
    total: u64,
    /// Offset of the first byte of the current line.
    line_start: u64,
}

impl<R: Read> Bounded<R> {
    pub(crate) fn new(inner: R) -> Self {
        Self::with_limits(inner, MAX_LOG_BYTES, MAX_LINE_BYTES)
    }

    fn with_limits(inner: R, max_total: u64, max_line: u64) -> Self {
        Self { inner, max_total, max_line, total: 0, line_start: 0 }
    }
}

impl<R: Read> Read for Bounded<R> {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        let n = self.inner.read(buf)?;
        let chunk = &buf[..n];
        let start = self.total;
        self.total += n as u64;
        if self.total > self.max_total {
            return Err(io::Error::new(
                io::ErrorKind::InvalidData,
                format!("larger than {} bytes ({}), the limit of a text input", self.max_total, binary(self.max_total)),
            ));
        }
        let Some(last) = chunk.iter().rposition(|&b| b == b'\n') else {
            return self.check(self.total).map(|()| n);
        };
        if n as u64 <= self.max_line {
            // Every line that starts and ends inside the chunk is shorter than the chunk, so
            // within the limit: only the line the chunk continues needs a check (two short
            // scans, from either end; no pass over the whole chunk).
            let first = chunk.iter().position(|&b| b == b'\n').unwrap_or(last);
            self.check(start + first as u64)?;
        } else {
            for (k, _) in chunk.iter().enumerate().filter(|(_, b)| **b == b'\n') {
                self.check(start + k as u64)?;
                self.line_start = start + k as u64 + 1;
            }
        }
        self.line_start = start + last as u64 + 1;
        Ok(n)
    }
}

impl<R> Bounded<R> {
    /// Whether the current line, reaching offset `end`, stays within the limit.
    fn check(&self, end: u64) -> io::Result<()> {
        if end - self.line_start > self.max_line {
            return Err(io::Error::new(
                io::ErrorKind::InvalidData,
                format!(
                    "the line starting at byte {} is longer than {} bytes ({}), the limit of a line of a text input \
                     (is it the right file?)",
                    self.line_start,
                    self.max_line,
                    binary(self.max_line)
                ),
            ));
        }
        Ok(())
    }
}

/// `n` bytes in the largest binary unit that divides it.
fn binary(n: u64) -> String {
    match n {
        n if n >= 1 << 30 && n % (1 << 30) == 0 => format!("{} GiB", n >> 30),
        n if n >= 1 << 20 && n % (1 << 20) == 0 => format!("{} MiB", n >> 20),
        n if n >= 1 << 10 && n % (1 << 10) == 0 => format!("{} KiB", n >> 10),
        n => format!("{n} bytes"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read_all(input: impl Read) -> Result<Vec<u8>, String> {
        let mut out = Vec::new();
        Bounded::new(input).read_to_end(&mut out).map_err(|e| e.to_string())?;
        Ok(out)
    }

    #[test]
    fn lines_up_to_the_limit_pass_and_a_longer_one_is_named() {
        let ok = format!("a,b\n{}\n1,2\n", "x".repeat(MAX_LINE_BYTES as usize));
        assert_eq!(read_all(ok.as_bytes()).unwrap().len(), ok.len());
        let bad = format!("a,b\n1,2\n{}\n", "x".repeat(MAX_LINE_BYTES as usize + 1));
        assert_eq!(
            read_all(bad.as_bytes()).unwrap_err(),
            "the line starting at byte 8 is longer than 1048576 bytes (1 MiB), the limit of a line of a text input \
             (is it the right file?)"
        );
    }

    #[test]
    fn an_endless_input_stops_at_a_line_limit_without_growing() {
        // /dev/zero as a log: no newline ever comes.
        assert_eq!(
            read_all(io::repeat(0)).unwrap_err(),
            "the line starting at byte 0 is longer than 1048576 bytes (1 MiB), the limit of a line of a text input \
             (is it the right file?)"
        );
    }

    #[test]
    fn line_offsets_and_limits_hold_across_small_reads() {
        // Reads of at most the line limit take the short path: the offset in the message is
        // that of the whole input.
        struct Trickle<'a>(&'a [u8]);
        impl Read for Trickle<'_> {
            fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
                let n = self.0.len().min(buf.len()).min(5);
                buf[..n].copy_from_slice(&self.0[..n]);
                self.0 = &self.0[n..];
                Ok(n)
            }
        }
        let text = b"ab\ncd\nefghijklmn\nxy\n";
        let mut out = Vec::new();
        let e = Bounded::with_limits(Trickle(text), 1 << 20, 8).read_to_end(&mut out).unwrap_err();
        assert_eq!(
            e.to_string(),
            "the line starting at byte 6 is longer than 8 bytes (8 bytes), the limit of a line of a text input (is it \
             the right file?)"
        );
        let mut out = Vec::new();
        Bounded::with_limits(Trickle(text), 1 << 20, 10).read_to_end(&mut out).unwrap();
        assert_eq!(out, text);
    }

    #[test]
    fn an_input_past_its_size_is_refused() {
        // Short lines, 4 KiB + 1 bytes in all (the same check as at 1 GiB).
        let lines = io::repeat(b'\n').take(4097);
        let mut out = Vec::new();
        let e = Bounded::with_limits(lines, 4096, 64).read_to_end(&mut out).unwrap_err();
        assert_eq!(e.to_string(), "larger than 4096 bytes (4 KiB), the limit of a text input");
        assert_eq!(binary(MAX_LOG_BYTES), "1 GiB");
    }
}
