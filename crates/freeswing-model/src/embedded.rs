//! The paper's arms, embedded so that every tool runs with no file at all.

use crate::arm_file::{ArmFile, ArmFileError, parse_arm};
use crate::chain::Chain;

/// Names and texts of the embedded arm files (the same files as `fixtures/arms/`).
pub const ARMS: [(&str, &str); 5] = [
    (
        "paper-planar",
        include_str!("../../../fixtures/arms/paper-planar.toml"),
    ),
    (
        "paper-planar-offset",
        include_str!("../../../fixtures/arms/paper-planar-offset.toml"),
    ),
    (
        "paper-planar-spring",
        include_str!("../../../fixtures/arms/paper-planar-spring.toml"),
    ),
    (
        "paper-planar-ends",
        include_str!("../../../fixtures/arms/paper-planar-ends.toml"),
    ),
    (
        "paper-spatial",
        include_str!("../../../fixtures/arms/paper-spatial.toml"),
    ),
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

/// The embedded arm called `name`, or `None` if there is none (the embedded files are tested to
/// load, so the inner result is always `Ok` in a released build).
///
/// ```
/// let arm = freeswing_model::embedded::load("paper-spatial").unwrap();
/// assert_eq!(arm.dof(), 4);
/// ```
pub fn load(name: &str) -> Option<Chain> {
    load_file(name).and_then(|r| r.ok()).map(|f| f.chain)
}
