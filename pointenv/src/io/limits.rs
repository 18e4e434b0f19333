//! Size checks against the file length, a byte-counting reader, and error helpers.
//!
//! Every reader checks a header's counts against what the file can hold *before* it
//! allocates or reads: an untrusted count never sizes an allocation on its own.

use std::io::{self, BufRead, Read};
use std::path::Path;

use crate::Error;

/// Longest header a reader accepts (PLY, PCD), and the longest text line.
pub(crate) const MAX_HEADER_BYTES: u64 = 1 << 20;

/// Points per chunk for chunked readers (also the progress-callback granularity).
pub(crate) const CHUNK_POINTS: usize = 1 << 16;

/// A `Malformed` error.
pub(crate) fn malformed(path: &Path, format: &'static str, reason: impl Into<String>) -> Error {
    Error::Malformed { path: path.to_path_buf(), format, reason: reason.into() }
}

/// An `Unsupported` error.
pub(crate) fn unsupported(path: &Path, format: &'static str, what: impl Into<String>) -> Error {
    Error::Unsupported { path: path.to_path_buf(), format, what: what.into() }
}

/// An I/O error while reading a body: a premature end of file is a malformed (truncated)
/// file, anything else an `Io` error.
pub(crate) fn read_error(path: &Path, format: &'static str, what: &str, e: io::Error) -> Error {
    if e.kind() == io::ErrorKind::UnexpectedEof {
        malformed(path, format, format!("file truncated: unexpected end of file {what}"))
    } else {
        Error::Io { path: path.to_path_buf(), source: e }
    }
}

/// An `Io` error.
pub(crate) fn io_error(path: &Path, e: io::Error) -> Error {
    Error::Io { path: path.to_path_buf(), source: e }
}

/// Checks that `count` records of `record_bytes` each fit in `available` bytes.
pub(crate) fn check_fits(
    path: &Path,
    format: &'static str,
    what: &str,
    count: u64,
    record_bytes: u64,
    available: u64,
) -> Result<(), Error> {
    match count.checked_mul(record_bytes) {
        Some(need) if need <= available => Ok(()),
        Some(need) => Err(malformed(
            path,
            format,
            format!(
                "header declares {count} {what} of {record_bytes} bytes ({need} bytes) but only \
                 {available} bytes follow the header (truncated file or wrong count)"
            ),
        )),
        None => Err(malformed(
            path,
            format,
            format!(
                "header declares {count} {what} of {record_bytes} bytes: more than any file holds"
            ),
        )),
    }
}

/// Initial capacity for `count` records when at most `max_by_size` can be in the file.
pub(crate) fn capacity(count: u64, max_by_size: u64) -> usize {
    usize::try_from(count.min(max_by_size)).unwrap_or(usize::MAX).min(isize::MAX as usize / 64)
}

/// A reader that counts the bytes consumed through it.
#[derive(Debug)]
pub(crate) struct Counting<R> {
    inner: R,
    /// Bytes consumed so far.
    pub(crate) pos: u64,
}

impl<R> Counting<R> {
    pub(crate) fn new(inner: R) -> Self {
        Self { inner, pos: 0 }
    }
}

impl<R: Read> Read for Counting<R> {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        let n = self.inner.read(buf)?;
        self.pos += n as u64;
        Ok(n)
    }
}

impl<R: BufRead> BufRead for Counting<R> {
    fn fill_buf(&mut self) -> io::Result<&[u8]> {
        self.inner.fill_buf()
    }

    fn consume(&mut self, amt: usize) {
        self.inner.consume(amt);
        self.pos += amt as u64;
    }
}

/// Reads one line (through `\n`, or to the end of input) into `buf`, at most `max` bytes.
/// Returns the bytes read (0 at end of input) or `None` when the line is longer than `max`.
pub(crate) fn read_line_bounded<R: BufRead>(
    src: &mut R,
    buf: &mut Vec<u8>,
    max: u64,
) -> io::Result<Option<usize>> {
    buf.clear();
    let n = (&mut *src).take(max).read_until(b'\n', buf)?;
    if n as u64 == max && buf.last() != Some(&b'\n') {
        return Ok(None);
    }
    Ok(Some(n))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn check_fits_rejects_overflow_and_short_files() {
        let p = Path::new("f");
        assert!(check_fits(p, "PLY", "vertices", 10, 12, 120).is_ok());
        assert!(check_fits(p, "PLY", "vertices", 11, 12, 120).is_err());
        assert!(check_fits(p, "PLY", "vertices", u64::MAX, 12, 120).is_err());
    }

    #[test]
    fn bounded_lines() {
        let mut src = &b"abc\ndefgh\nij"[..];
        let mut buf = Vec::new();
        assert_eq!(read_line_bounded(&mut src, &mut buf, 8).unwrap(), Some(4));
        assert_eq!(read_line_bounded(&mut src, &mut buf, 4).unwrap(), None);
        let mut src = &b"ij"[..];
        assert_eq!(read_line_bounded(&mut src, &mut buf, 4).unwrap(), Some(2));
        assert_eq!(read_line_bounded(&mut src, &mut buf, 4).unwrap(), Some(0));
    }
}
