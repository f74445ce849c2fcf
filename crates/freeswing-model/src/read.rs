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
    let meta = std::fs::metadata(path).map_err(|e| ReadFailure::Io(explained(path, e)))?;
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

/// The most symbolic links followed from one path before it counts as a loop (Linux's own
/// limit is 40).
const MAX_LINKS: usize = 64;

/// `error`, said more plainly where the platform's words are obscure: a path whose symbolic
/// links lead back to themselves is named a loop (the system says "too many levels of symbolic
/// links").
fn explained(path: &Path, error: std::io::Error) -> std::io::Error {
    let mut seen = std::collections::HashSet::new();
    let mut at = path.to_path_buf();
    for _ in 0..MAX_LINKS {
        let Ok(target) = std::fs::read_link(&at) else {
            return error;
        };
        let next = match at.parent() {
            Some(dir) if target.is_relative() => dir.join(&target),
            _ => target,
        };
        if !seen.insert(next.clone()) {
            return std::io::Error::other(format!(
                "it is a loop of symbolic links (following them comes back to {})",
                next.display()
            ));
        }
        at = next;
    }
    std::io::Error::other(format!(
        "it is a chain of more than {MAX_LINKS} symbolic links (a loop, or too long to follow)"
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[cfg(unix)]
    #[test]
    fn a_loop_of_symbolic_links_is_named() {
        let dir = std::env::temp_dir().join(format!("freeswing-read-loop-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let (a, b) = (dir.join("a.urdf"), dir.join("b.urdf"));
        std::os::unix::fs::symlink("b.urdf", &a).unwrap();
        std::os::unix::fs::symlink("a.urdf", &b).unwrap();
        match read_bounded(&a, 1024) {
            Err(ReadFailure::Io(e)) => {
                assert!(e.to_string().contains("loop of symbolic links"), "{e}")
            }
            other => panic!("{other:?}"),
        }
        // A link to a missing file keeps the system's own words.
        let dangling = dir.join("c.urdf");
        std::os::unix::fs::symlink("missing.urdf", &dangling).unwrap();
        match read_bounded(&dangling, 1024) {
            Err(ReadFailure::Io(e)) => assert_eq!(e.kind(), std::io::ErrorKind::NotFound),
            other => panic!("{other:?}"),
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
