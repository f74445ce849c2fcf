//! Writing results to stdout: JSON or text, with write errors reported instead of panicking.

use crate::error::CliError;
use serde::Serialize;
use std::io::Write;

/// Writes `value` as pretty JSON and a newline to stdout.
pub(crate) fn print_json<T: Serialize>(value: &T) -> Result<(), CliError> {
    let mut out = std::io::stdout().lock();
    serde_json::to_writer_pretty(&mut out, value).map_err(std::io::Error::from)?;
    writeln!(out)?;
    out.flush()?;
    Ok(())
}

/// Writes `text` to stdout.
pub(crate) fn print_text(text: &str) -> Result<(), CliError> {
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes())?;
    out.flush()?;
    Ok(())
}

/// A 3-vector as an array.
pub(crate) fn arr3(v: &freeswing_model::Vec3) -> [f64; 3] {
    [v.x, v.y, v.z]
}

/// Where `--json FILE` asked for JSON: `Ok(true)` when it went to stdout (`-`, so nothing else
/// should be printed), `Ok(false)` when written to a file or not asked for.
pub(crate) fn write_json_to<T: Serialize>(
    target: Option<&std::path::Path>,
    value: &T,
) -> Result<bool, CliError> {
    match target {
        Some(p) if p.as_os_str() == "-" => {
            print_json(value)?;
            Ok(true)
        }
        Some(p) => {
            let text = serde_json::to_string(value).map_err(std::io::Error::from)?;
            std::fs::write(p, text).map_err(|source| CliError::WriteFile {
                path: p.display().to_string(),
                source,
            })?;
            Ok(false)
        }
        None => Ok(false),
    }
}

/// Refuses, before any work, a picture path that is not `.svg` or `.png`.
pub(crate) fn check_picture_path(path: Option<&std::path::Path>) -> Result<(), CliError> {
    match path {
        Some(p) if !freeswing::picture::Scene::supported(p) => Err(CliError::Usage(format!(
            "{}: pictures are written as .svg or .png",
            p.display()
        ))),
        _ => Ok(()),
    }
}
