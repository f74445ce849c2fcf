//! URDF loading: a URDF file to the same [`Chain`] the D-H constructors build, so everything
//! downstream works on URDF arms unchanged.
//!
//! urdf-rs is the raw parser; a pre-pass with roxmltree (size and depth caps, every number
//! checked) runs first, and the chain building (tip, merged fixed joints, lumped branches) is
//! our own. See `docs/ARCHITECTURE.md`.

mod error;
mod prepass;
mod tree;

pub use error::{UrdfError, UrdfProblem, UrdfWarning};

use crate::chain::Chain;
use crate::read::{ReadFailure, read_bounded};
use crate::spatial::Vec3;
use std::path::Path;

/// Largest URDF file accepted, in bytes.
pub const MAX_URDF_BYTES: usize = 16 << 20;
/// Deepest element nesting accepted (real URDF files nest about 6 deep).
pub const MAX_URDF_DEPTH: usize = 64;

/// Choices for turning a URDF tree into a chain.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct UrdfOptions {
    /// The chain's tip link; by default the single leaf link.
    pub tip: Option<String>,
    /// Values of the movable joints off the chain (fingers, grippers), by joint name; those not
    /// given are 0 (a mimic joint follows its master), clamped into their limits.
    pub branch_q: Vec<(String, f64)>,
    /// Physical gravity in the root frame; by default `[0, 0, -9.81]`.
    pub gravity: Option<Vec3>,
    /// Accept a mimic joint off the chain whose master is on the chain, frozen at its value
    /// with the master at 0 (with a warning). By default such a file is refused
    /// ([`UrdfProblem::MimicOfChainJoint`]): the frozen links would not follow their master.
    pub freeze_mimic: bool,
}

/// A chain built from a URDF file.
#[derive(Clone, Debug)]
pub struct UrdfArm {
    /// The chain, root to tip.
    pub chain: Chain,
    /// Where the file came from.
    pub origin: String,
    /// The URDF names of the chain's joints, base first.
    pub joint_names: Vec<String>,
    /// The root link.
    pub root_link: String,
    /// The tip link.
    pub tip_link: String,
    /// The values the branch joints were lumped at.
    pub branch_values: Vec<(String, f64)>,
    /// Things the user should know: massless links, clamped branch values, dropped inertias.
    pub warnings: Vec<UrdfWarning>,
}

/// Parses URDF text (`origin` names it in errors) into a chain. Never panics, whatever the bytes.
///
/// ```
/// use freeswing_model::{UrdfOptions, parse_urdf};
/// let text = r#"<robot name="one">
///   <link name="base"/>
///   <link name="arm"><inertial><origin xyz="0.5 0 0"/><mass value="2"/>
///     <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
///   <joint name="shoulder" type="revolute"><parent link="base"/><child link="arm"/>
///     <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
/// </robot>"#;
/// let arm = parse_urdf(text, "inline", &UrdfOptions::default())?;
/// assert_eq!(arm.chain.dof(), 1);
/// assert_eq!(arm.joint_names, ["shoulder"]);
/// # Ok::<(), freeswing_model::UrdfError>(())
/// ```
pub fn parse_urdf(text: &str, origin: &str, opts: &UrdfOptions) -> Result<UrdfArm, UrdfError> {
    let outline = prepass::check(text, origin)?;
    // Appearance (visuals, collisions, materials) plays no part in gravity torques: blanked, so
    // that what urdfdom and Pinocchio ignore (a texture without a file) cannot refuse the file.
    let text = prepass::blanked(text, &outline.appearance);
    let robot = std::panic::catch_unwind(|| urdf_rs::read_from_string(&text))
        .map_err(|_| UrdfError::new(origin, UrdfProblem::Parser("urdf-rs panicked".into())))?
        .map_err(|e| UrdfError::new(origin, UrdfProblem::Parser(e.to_string())))?;
    let mut arm = tree::build(origin, &outline, &robot, opts)?;
    arm.warnings.extend(
        outline
            .bare_textures
            .iter()
            .map(|&line| UrdfWarning::TextureWithoutFile { line }),
    );
    Ok(arm)
}

/// Reads and parses a URDF file (a regular file of at most [`MAX_URDF_BYTES`]; a `.xacro` file is
/// recognised and refused with the advice to expand it first).
pub fn load_urdf_file(path: &Path, opts: &UrdfOptions) -> Result<UrdfArm, UrdfError> {
    let origin = path.display().to_string();
    if path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("xacro"))
    {
        return Err(UrdfError::new(&origin, UrdfProblem::Xacro));
    }
    let bytes = read_bounded(path, MAX_URDF_BYTES).map_err(|f| {
        UrdfError::new(
            &origin,
            match f {
                ReadFailure::Io(e) => read_problem(&e),
                ReadFailure::NotRegular => UrdfProblem::NotAFile,
                ReadFailure::TooLarge => UrdfProblem::TooLarge,
            },
        )
    })?;
    let text = String::from_utf8(bytes).map_err(|e| {
        UrdfError::new(
            &origin,
            UrdfProblem::Xml(format!("the file is not UTF-8: {e}")),
        )
    })?;
    parse_urdf(&text, &origin, opts)
}

fn read_problem(e: &std::io::Error) -> UrdfProblem {
    UrdfProblem::Read {
        kind: e.kind(),
        message: e.to_string(),
    }
}
