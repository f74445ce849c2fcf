//! Resolving the ARM argument: a file, or an embedded arm.

use crate::error::CliError;
use freeswing_model::{ArmFile, embedded, load_arm_file};
use std::path::Path;

/// Loads `arm`: an existing file path, else an embedded arm name.
pub(crate) fn load(arm: &str) -> Result<ArmFile, CliError> {
    let path = Path::new(arm);
    if path.is_file() {
        return Ok(load_arm_file(path)?);
    }
    match embedded::load_file(arm) {
        Some(r) => Ok(r?),
        None if path.exists()
            || arm.contains(std::path::MAIN_SEPARATOR)
            || arm.ends_with(".toml") =>
        {
            // Let the loader report what is wrong with the path.
            Ok(load_arm_file(path)?)
        }
        None => Err(CliError::UnknownArm {
            name: arm.into(),
            known: embedded::names().collect::<Vec<_>>().join(", "),
        }),
    }
}
