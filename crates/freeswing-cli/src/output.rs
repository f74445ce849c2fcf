//! Writing results: JSON (to stdout or a file, every document tagged with its schema) or text,
//! with write errors reported instead of panicking.

use crate::error::CliError;
use serde::Serialize;
use std::io::Write;
use std::path::Path;

/// The schema every JSON document names (docs/json.md); bumped on a breaking change.
pub(crate) const SCHEMA: &str = "freeswing/1";

/// A JSON document: the schema tag, then the command's own fields.
#[derive(Serialize)]
struct Document<'a, T: Serialize> {
    schema: &'static str,
    #[serde(flatten)]
    body: &'a T,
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

/// Writes `text` to stdout.
pub(crate) fn print_text(text: &str) -> Result<(), CliError> {
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes())?;
    out.flush()?;
    Ok(())
}

/// A 3-vector as an array.
pub(crate) fn arr3(v: &freeswing::Vec3) -> [f64; 3] {
    [v.x, v.y, v.z]
}

/// The one `--json [FILE]` convention of every command: JSON on stdout when given without a file
/// (or as `-`), else into FILE. Returns `Ok(true)` when it went to stdout (nothing else should be
/// printed), `Ok(false)` when written to a file or not asked for.
pub(crate) fn write_json_to<T: Serialize>(
    target: Option<&Path>,
    value: &T,
) -> Result<bool, CliError> {
    match target {
        Some(p) if p.as_os_str() == "-" => {
            print_json(value)?;
            Ok(true)
        }
        Some(p) => {
            let doc = Document {
                schema: SCHEMA,
                body: value,
            };
            let text = serde_json::to_string(&doc).map_err(std::io::Error::from)?;
            std::fs::write(p, text).map_err(|error| CliError::WriteFile {
                path: p.display().to_string(),
                error,
            })?;
            Ok(false)
        }
        None => Ok(false),
    }
}

/// Refuses, before any work, a picture path that is not `.svg` or `.png`.
pub(crate) fn check_picture_path(path: Option<&Path>) -> Result<(), CliError> {
    match path {
        Some(p) if !freeswing::picture::Scene::supported(p) => Err(CliError::Usage(format!(
            "{}: pictures are written as .svg or .png",
            p.display()
        ))),
        _ => Ok(()),
    }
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
