//! Reading a text input (schedule, vehicle file, measurements, design configuration) with a
//! size cap, so that a wrong path (`/dev/zero`, a disk image) fails with a message instead of
//! filling the memory.
use std::io::Read;
use std::path::Path;

/// The largest text input the toolkit reads: 1 GiB (a measurement file of five million
/// 200-byte rows).
pub const MAX_TEXT_BYTES: u64 = 1 << 30;

/// The contents of the UTF-8 text file `path`, at most [`MAX_TEXT_BYTES`] long. A regular file
/// is measured before it is read; anything else (a pipe, a device) is read up to the cap.
pub fn read_text(path: &Path) -> std::io::Result<String> {
    let too_big = || {
        std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!("larger than {MAX_TEXT_BYTES} bytes (1 GiB), the limit of a text input"),
        )
    };
    let file = std::fs::File::open(path)?;
    let meta = file.metadata()?;
    if meta.is_dir() {
        return Err(std::io::Error::new(std::io::ErrorKind::InvalidInput, "is a folder, not a file"));
    }
    if meta.is_file() && meta.len() > MAX_TEXT_BYTES {
        return Err(too_big());
    }
    let mut text = String::new();
    file.take(MAX_TEXT_BYTES + 1).read_to_string(&mut text)?;
    if text.len() as u64 > MAX_TEXT_BYTES {
        return Err(too_big());
    }
    Ok(text)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A sparse file just over the cap is refused from its size, without reading it.
    #[test]
    fn files_over_the_cap_are_refused_unread() {
        let dir = std::env::temp_dir().join(format!("text-cap-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("big.csv");
        let f = std::fs::File::create(&path).unwrap();
        f.set_len(MAX_TEXT_BYTES + 1).unwrap();
        let start = std::time::Instant::now();
        let e = read_text(&path).unwrap_err().to_string();
        assert!(start.elapsed().as_secs_f64() < 1.0);
        assert_eq!(e, "larger than 1073741824 bytes (1 GiB), the limit of a text input");
        std::fs::write(&path, "t_start_s\n").unwrap();
        assert_eq!(read_text(&path).unwrap(), "t_start_s\n");
        assert!(read_text(&dir).unwrap_err().to_string().contains("folder"));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
