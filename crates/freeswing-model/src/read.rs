//! Reading input files with bounded work: only regular files, and never more than a cap.

use std::io::Read;
use std::path::Path;

/// Why a file was not read.
#[derive(Debug)]
pub(crate) enum ReadFailure {
    /// The I/O error (missing file, no permission, ...).
    Io(std::io::Error),
    /// A FIFO, a device, a directory: not something to read an arm from.
    NotRegular,
    /// More than the cap (the count is the cap plus one: reading stopped there).
    TooLarge,
}

/// The bytes of the regular file at `path`, refusing anything else and reading at most `cap + 1`
/// bytes whatever the file's metadata says (a file can grow, `/proc` files report size 0).
pub(crate) fn read_bounded(path: &Path, cap: usize) -> Result<Vec<u8>, ReadFailure> {
    let meta = std::fs::metadata(path).map_err(ReadFailure::Io)?;
    if !meta.is_file() {
        return Err(ReadFailure::NotRegular);
    }
    if meta.len() > cap as u64 {
        return Err(ReadFailure::TooLarge);
    }
    let file = std::fs::File::open(path).map_err(ReadFailure::Io)?;
    // Opened: check again (the path could have been swapped for a FIFO in between).
    let opened = file.metadata().map_err(ReadFailure::Io)?;
    if !opened.is_file() {
        return Err(ReadFailure::NotRegular);
    }
    let mut bytes = Vec::new();
    file.take(cap as u64 + 1)
        .read_to_end(&mut bytes)
        .map_err(ReadFailure::Io)?;
    if bytes.len() > cap {
        return Err(ReadFailure::TooLarge);
    }
    Ok(bytes)
}
