//! The paper's arms, embedded so that every tool runs with no file at all.

use crate::arm_file::{ArmFile, ArmFileError, parse_arm};
use crate::chain::Chain;
use crate::load::LoadError;

/// Names and texts of the embedded arm files (`crates/freeswing-model/arms/`).
pub const ARMS: [(&str, &str); 6] = [
    ("paper-planar", include_str!("../arms/paper-planar.toml")),
    (
        "paper-planar-offset",
        include_str!("../arms/paper-planar-offset.toml"),
    ),
    (
        "paper-planar-spring",
        include_str!("../arms/paper-planar-spring.toml"),
    ),
    (
        "paper-planar-ends",
        include_str!("../arms/paper-planar-ends.toml"),
    ),
    (
        "paper-planar-limited",
        include_str!("../arms/paper-planar-limited.toml"),
    ),
    ("paper-spatial", include_str!("../arms/paper-spatial.toml")),
];

/// The names of the embedded arms.
pub fn names() -> impl Iterator<Item = &'static str> {
    ARMS.iter().map(|(n, _)| *n)
}

/// The embedded arm file called `name`, or `None` if there is none.
pub fn load_file(name: &str) -> Option<Result<ArmFile, ArmFileError>> {
    ARMS.iter()
        .find(|(n, _)| *n == name)
        .map(|(n, text)| parse_arm(text, &format!("embedded arm {n}")))
}

/// The embedded arm called `name`; [`LoadError::UnknownArm`] when there is none (the embedded
/// files themselves are tested to load).
///
/// ```
/// let arm = freeswing_model::embedded::load("paper-spatial")?;
/// assert_eq!(arm.dof(), 4);
/// assert!(freeswing_model::embedded::load("no-such-arm").is_err());
/// # Ok::<(), freeswing_model::LoadError>(())
/// ```
pub fn load(name: &str) -> Result<Chain, LoadError> {
    match load_file(name) {
        Some(r) => Ok(r?.chain),
        None => Err(LoadError::UnknownArm {
            name: name.into(),
            known: names().collect(),
        }),
    }
}
