//! Reading input files with a bound: a character device such as
//! `/dev/zero` never ends, and a FIFO may never be written. Inputs a user
//! names (images, cameras, scenes) may be streams (`/dev/stdin`), read up
//! to a limit; the files of the table cache must be regular files.

use crate::error::{Error, Result};
use std::io::Read;
use std::path::Path;

/// The largest text input read (scene, camera and atmosphere files are a
/// few kB; the largest manifest tens of kB).
pub const MAX_TEXT_BYTES: u64 = 16 << 20;

fn refuse(path: &Path, reason: String) -> Error {
    Error::io(path, std::io::Error::other(reason))
}

/// Reads at most `limit` bytes from `reader`; more is an error naming
/// `path` (so an endless stream ends).
pub fn read_at_most(mut reader: impl Read, limit: u64, path: &Path) -> Result<Vec<u8>> {
    let mut bytes = Vec::new();
    (&mut reader)
        .take(limit.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(|e| Error::io(path, e))?;
    if bytes.len() as u64 > limit {
        return Err(refuse(
            path,
            format!("is longer than the {limit} bytes it may hold (an endless stream, such as a device?)"),
        ));
    }
    Ok(bytes)
}

/// Reads a file or stream of at most `limit` bytes.
pub fn read_bounded(path: &Path, limit: u64) -> Result<Vec<u8>> {
    let f = std::fs::File::open(path).map_err(|e| Error::io(path, e))?;
    read_at_most(f, limit, path)
}

/// Reads a UTF-8 text file or stream of at most [`MAX_TEXT_BYTES`].
pub fn read_text(path: &Path) -> Result<String> {
    let bytes = read_bounded(path, MAX_TEXT_BYTES)?;
    String::from_utf8(bytes).map_err(|_| refuse(path, "is not UTF-8 text".into()))
}

/// Reads a regular file (symlinks followed) of at most `limit` bytes:
/// for files that only aresky writes, such as the table cache's, where a
/// device, FIFO or folder in their place is damage, not a stream.
pub fn read_regular(path: &Path, limit: u64) -> Result<Vec<u8>> {
    let meta = std::fs::metadata(path).map_err(|e| Error::io(path, e))?;
    if !meta.is_file() {
        return Err(refuse(path, "is not a regular file".into()));
    }
    if meta.len() > limit {
        return Err(refuse(
            path,
            format!("holds {} bytes, more than the {limit} expected", meta.len()),
        ));
    }
    read_bounded(path, limit)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn endless_streams_end_at_the_limit() {
        let zero = Path::new("/dev/zero");
        let e = read_bounded(zero, 1000).unwrap_err().to_string();
        assert!(e.contains("1000 bytes"), "{e}");
        assert!(read_regular(zero, 1000)
            .unwrap_err()
            .to_string()
            .contains("not a regular file"));
        let dir = tempfile::tempdir().unwrap();
        let f = dir.path().join("f");
        std::fs::write(&f, [7u8; 10]).unwrap();
        assert_eq!(read_regular(&f, 10).unwrap(), [7u8; 10]);
        assert!(read_regular(&f, 9)
            .unwrap_err()
            .to_string()
            .contains("10 bytes"));
        assert!(read_regular(dir.path(), 9).is_err());
    }
}
