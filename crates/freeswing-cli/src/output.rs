//! Writing results: JSON (to stdout or a file, every document tagged with its schema) or text,
//! with write errors reported instead of panicking.

use crate::error::CliError;
use serde::Serialize;
use std::io::Write;
use std::path::{Path, PathBuf};

/// The schema every JSON document names (docs/json.md); bumped on a breaking change.
pub(crate) const SCHEMA: &str = "freeswing/2";

/// A JSON document: the schema tag, then the command's own fields.
#[derive(Serialize)]
struct Document<'a, T: Serialize> {
    schema: &'static str,
    #[serde(flatten)]
    body: &'a T,
}

/// `value` as the JSON document a `--json FILE` holds (the schema tag first).
pub(crate) fn document<T: Serialize>(value: &T) -> Result<Vec<u8>, CliError> {
    let doc = Document {
        schema: SCHEMA,
        body: value,
    };
    Ok(serde_json::to_vec(&doc).map_err(std::io::Error::from)?)
}

/// Writes `value` as pretty JSON and a newline to stdout.
fn print_json<T: Serialize>(value: &T) -> Result<(), CliError> {
    let mut out = std::io::stdout().lock();
    let doc = Document {
        schema: SCHEMA,
        body: value,
    };
    serde_json::to_writer_pretty(&mut out, &doc).map_err(std::io::Error::from)?;
    writeln!(out)?;
    out.flush()?;
    Ok(())
}

/// `text` with control characters other than line breaks and tabs written visibly as
/// `\u{..}`, so that names from a file cannot move the cursor or ring the terminal.
pub(crate) fn terminal_safe(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        if c.is_control() && c != '\n' && c != '\t' {
            out.push_str(&c.escape_unicode().to_string());
        } else {
            out.push(c);
        }
    }
    out
}

/// Writes `text` to stdout (control characters made visible, [`terminal_safe`]).
pub(crate) fn print_text(text: &str) -> Result<(), CliError> {
    let mut out = std::io::stdout().lock();
    out.write_all(terminal_safe(text).as_bytes())?;
    out.flush()?;
    Ok(())
}

/// A 3-vector as an array.
pub(crate) fn arr3(v: &freeswing::Vec3) -> [f64; 3] {
    [v.x, v.y, v.z]
}

/// Where `--json` asked for JSON on stdout (`--json` alone or `--json -`).
pub(crate) fn json_to_stdout(target: Option<&Path>) -> bool {
    target.is_some_and(|p| p.as_os_str() == "-")
}

/// Prints the JSON document on stdout when `--json` asked for stdout; returns whether it did
/// (then nothing else should go to stdout).
pub(crate) fn json_on_stdout<T: Serialize>(
    target: Option<&Path>,
    value: &T,
) -> Result<bool, CliError> {
    if json_to_stdout(target) {
        print_json(value)?;
        Ok(true)
    } else {
        Ok(false)
    }
}

/// The files a command will write, checked before any computation (every path distinct, with
/// the right extension, in a folder that exists and takes a new file), queued while the command
/// works, and written whole or not at all at the end.
pub(crate) struct Outputs {
    picture: Option<PathBuf>,
    json: Option<PathBuf>,
    staged: Vec<(PathBuf, Vec<u8>)>,
    seen: Vec<PathBuf>,
}

impl Outputs {
    /// Checks `picture` (`--out`) and `json` (`--json FILE`; `-` is stdout, not a file).
    pub(crate) fn check(picture: Option<&Path>, json: Option<&Path>) -> Result<Self, CliError> {
        if let Some(p) = picture
            && !freeswing::picture::Scene::supported(p)
        {
            return Err(CliError::Usage(format!(
                "{}: pictures are written as .svg or .png",
                p.display()
            )));
        }
        let json_file = json.filter(|p| p.as_os_str() != "-");
        let mut seen: Vec<PathBuf> = Vec::new();
        for p in picture.into_iter().chain(json_file) {
            let key = normalised(p)?;
            if seen.contains(&key) {
                return Err(CliError::Usage(format!(
                    "{}: the picture and the JSON would be written to the same file",
                    p.display()
                )));
            }
            writable_folder(p)?;
            seen.push(key);
        }
        Ok(Outputs {
            picture: picture.map(Path::to_path_buf),
            json: json_file.map(Path::to_path_buf),
            staged: Vec::new(),
            seen,
        })
    }

    /// Checks one more output file (`--npy`) as [`Outputs::check`] checks its own: distinct
    /// from the others, in a folder that takes a new file.
    pub(crate) fn also(&mut self, path: &Path) -> Result<(), CliError> {
        let key = normalised(path)?;
        if self.seen.contains(&key) {
            return Err(CliError::Usage(format!(
                "{}: two outputs would be written to the same file",
                path.display()
            )));
        }
        writable_folder(path)?;
        self.seen.push(key);
        Ok(())
    }

    /// Queues `bytes` for `path` (checked with [`Outputs::also`]).
    pub(crate) fn stage(&mut self, path: &Path, bytes: Vec<u8>) {
        self.staged.push((path.to_path_buf(), bytes));
    }

    /// Queues the picture `scene` makes, when one was asked for.
    pub(crate) fn picture(
        &mut self,
        scene: impl FnOnce() -> Result<freeswing::picture::Scene, CliError>,
    ) -> Result<(), CliError> {
        if let Some(p) = &self.picture {
            let bytes = scene()?.encode(p)?;
            self.staged.push((p.clone(), bytes));
        }
        Ok(())
    }

    /// Queues the JSON document, when a file was asked for.
    pub(crate) fn json<T: Serialize>(&mut self, value: &T) -> Result<(), CliError> {
        if let Some(p) = &self.json {
            let bytes = document(value)?;
            self.staged.push((p.clone(), bytes));
        }
        Ok(())
    }

    /// Writes every queued file whole, or none: all go to temporary files beside their targets
    /// first, and only when all are written are they renamed into place. Returns the paths.
    pub(crate) fn commit(self) -> Result<Vec<PathBuf>, CliError> {
        let mut written: Vec<(PathBuf, PathBuf)> = Vec::new();
        for (path, bytes) in &self.staged {
            let tmp = freeswing::temporary_sibling(path);
            let result = std::fs::File::create(&tmp).and_then(|mut f| {
                f.write_all(bytes)?;
                f.sync_all()
            });
            if let Err(error) = result {
                let _ = std::fs::remove_file(&tmp);
                for (t, _) in &written {
                    let _ = std::fs::remove_file(t);
                }
                return Err(CliError::WriteFile {
                    path: path.display().to_string(),
                    error,
                });
            }
            written.push((tmp, path.clone()));
        }
        for (tmp, path) in &written {
            std::fs::rename(tmp, path).map_err(|error| {
                let _ = std::fs::remove_file(tmp);
                CliError::WriteFile {
                    path: path.display().to_string(),
                    error,
                }
            })?;
        }
        Ok(written.into_iter().map(|(_, p)| p).collect())
    }
}

/// A path with its folder resolved, so that two spellings of one file compare equal.
fn normalised(p: &Path) -> Result<PathBuf, CliError> {
    let name = p
        .file_name()
        .ok_or_else(|| CliError::Usage(format!("{}: not a file name", p.display())))?;
    let folder = folder_of(p)
        .canonicalize()
        .map_err(|error| CliError::WriteFile {
            path: p.display().to_string(),
            error,
        })?;
    Ok(folder.join(name))
}

fn folder_of(p: &Path) -> PathBuf {
    match p.parent() {
        Some(f) if !f.as_os_str().is_empty() => f.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// Refuses a path that exists but is not a regular file (a folder, a device: it is never
/// replaced), or whose folder is missing or takes no new file.
fn writable_folder(p: &Path) -> Result<(), CliError> {
    if p.exists() && !p.is_file() {
        return Err(CliError::Usage(format!(
            "{}: exists and is not a regular file; outputs go to regular files",
            p.display()
        )));
    }
    let probe = freeswing::temporary_sibling(p);
    std::fs::File::create(&probe).map_err(|error| CliError::WriteFile {
        path: p.display().to_string(),
        error,
    })?;
    let _ = std::fs::remove_file(&probe);
    Ok(())
}

/// A number for a table: `decimals` places, in exponent form from 10^7 up so that a huge value
/// stays short, and never `-0`.
pub(crate) fn number(x: f64, decimals: usize) -> String {
    let x = if x == 0.0 { 0.0 } else { x };
    if x.is_finite() && x.abs() >= 1e7 {
        format!("{x:.decimals$e}")
    } else {
        let s = format!("{x:.decimals$}");
        if s.trim_start_matches('-')
            .chars()
            .all(|c| c == '0' || c == '.')
        {
            s.trim_start_matches('-').to_string()
        } else {
            s
        }
    }
}

/// [`number`] with trailing zeros (and a trailing point) removed.
pub(crate) fn short_number(x: f64, decimals: usize) -> String {
    let s = number(x, decimals);
    if s.contains('e') || !s.contains('.') {
        return s;
    }
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// Ends a command: writes the queued files and the JSON file whole, then prints the JSON document
/// on stdout when `--json` asked for it, else `text` and a line for each file written.
pub(crate) fn finish<T: Serialize>(
    mut outputs: Outputs,
    json: Option<&Path>,
    value: &T,
    text: impl FnOnce() -> String,
) -> Result<(), CliError> {
    outputs.json(value)?;
    let written = outputs.commit()?;
    if json_on_stdout(json, value)? {
        return Ok(());
    }
    let mut t = text();
    for p in written {
        t.push_str(&format!("wrote {}\n", p.display()));
    }
    print_text(&t)
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir =
            std::env::temp_dir().join(format!("freeswing-outputs-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn outputs_are_written_all_or_none() {
        let dir = scratch("commit");
        let good = dir.join("good.json");
        let gone = dir.join("gone");
        std::fs::create_dir_all(&gone).unwrap();
        let bad = gone.join("bad.json");
        let outputs = Outputs {
            picture: None,
            json: None,
            staged: vec![
                (good.clone(), b"one".to_vec()),
                (bad.clone(), b"two".to_vec()),
            ],
            seen: Vec::new(),
        };
        // The second folder disappears after the check: the commit fails and leaves nothing.
        std::fs::remove_dir_all(&gone).unwrap();
        assert!(outputs.commit().is_err());
        assert!(!good.exists() && !bad.exists());
        assert_eq!(
            std::fs::read_dir(&dir).unwrap().count(),
            0,
            "no temporary file left"
        );
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn bad_outputs_are_refused_before_any_work() {
        let dir = scratch("check");
        let a = dir.join("a.svg");
        assert!(Outputs::check(Some(&a), Some(&dir.join("a.json"))).is_ok());
        // The same file twice, spelled two ways.
        let same = dir.join(".").join("a.svg");
        assert!(Outputs::check(Some(&a), Some(&same)).is_err());
        assert!(Outputs::check(Some(&dir.join("a.txt")), None).is_err());
        assert!(Outputs::check(None, Some(&dir.join("missing/a.json"))).is_err());
        assert!(Outputs::check(None, Some(&dir)).is_err());
        assert!(Outputs::check(None, Some(Path::new("/dev/null"))).is_err());
        assert!(Outputs::check(None, Some(Path::new("-"))).is_ok());
        assert_eq!(
            std::fs::read_dir(&dir).unwrap().count(),
            0,
            "the checks leave nothing"
        );
        let _ = std::fs::remove_dir_all(&dir);
    }
}
