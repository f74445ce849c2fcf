//! Loading any arm by one name: a TOML arm file, a URDF file, or an embedded arm.

use crate::arm_file::{ArmFile, ArmFileError, load_arm_file};
use crate::dh::{DhConvention, DhParams};
use crate::error::ModelError;
use crate::spatial::Vec3;
use crate::urdf::{UrdfArm, UrdfError, UrdfOptions, UrdfWarning, load_urdf_file};
use crate::{Chain, embedded};
use std::io::Read;
use std::path::Path;

/// Choices for [`load`].
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LoadOptions {
    /// URDF arms: the chain's tip link (default: the single leaf link).
    pub tip: Option<String>,
    /// URDF arms: values of movable joints off the chain (fingers, grippers), by joint name.
    pub branch_q: Vec<(String, f64)>,
    /// Physical gravity in the base frame, replacing the arm's own (arm files carry one, URDF
    /// arms default to `[0, 0, -9.81]`).
    pub gravity: Option<Vec3>,
    /// URDF arms: accept mimic joints off the chain that follow a joint on it, frozen
    /// ([`UrdfOptions::freeze_mimic`]).
    pub freeze_mimic: bool,
    /// Keep the model exact: no turn of gravity onto a base joint whose gravity torque is
    /// negligible ([`Chain::aligned_gravity`]; by default such a turn is made and reported in
    /// [`LoadedArm::aligned`]).
    pub exact_torque: bool,
}

impl LoadOptions {
    fn has_urdf_options(&self) -> bool {
        self.tip.is_some() || !self.branch_q.is_empty() || self.freeze_mimic
    }
}

/// The format an arm came in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ArmFormat {
    /// A TOML arm file (`docs/arm-format.md`), or an embedded one.
    Toml,
    /// A URDF file.
    Urdf,
}

impl ArmFormat {
    /// `"toml"` or `"urdf"`.
    pub fn as_str(self) -> &'static str {
        match self {
            ArmFormat::Toml => "toml",
            ArmFormat::Urdf => "urdf",
        }
    }
}

/// What a URDF file said beyond the chain.
#[derive(Clone, Debug, PartialEq)]
pub struct UrdfDetails {
    /// The root link.
    pub root_link: String,
    /// The tip link.
    pub tip_link: String,
    /// The values the branch joints were lumped at.
    pub branch_values: Vec<(String, f64)>,
}

/// An arm ready for analysis, with what its source said beyond the chain.
#[derive(Clone, Debug)]
pub struct LoadedArm {
    /// The chain.
    pub chain: Chain,
    /// Where it came from: a path, or `embedded arm NAME`.
    pub origin: String,
    /// TOML or URDF.
    pub format: ArmFormat,
    /// TOML arms: the file's D-H convention.
    pub convention: Option<DhConvention>,
    /// TOML arms: each joint's D-H row, where the joint was given as one (one entry per joint).
    pub dh: Vec<Option<DhParams>>,
    /// URDF arms: root and tip links and branch values.
    pub urdf: Option<UrdfDetails>,
    /// How gravity was turned onto a base joint whose torque was negligible (`None`: not, or
    /// [`LoadOptions::exact_torque`]).
    pub aligned: Option<crate::GravityAlignment>,
    /// What the user should know about how the file became a chain.
    pub warnings: Vec<UrdfWarning>,
}

impl LoadedArm {
    /// Everything the user should know about this arm, in words: how the file became a chain
    /// ([`LoadedArm::warnings`]), each body without mass, and gravity of zero (no torque on any
    /// joint anywhere).
    pub fn notes(&self) -> Vec<String> {
        let chain = &self.chain;
        let mut notes: Vec<String> = self.warnings.iter().map(|w| w.to_string()).collect();
        for (j, joint) in chain.joint_indices().zip(chain.joints()) {
            if joint.link().is_massless() {
                notes.push(format!("the body moved by {j} has no mass"));
            }
        }
        if chain.gravity().norm() == 0.0 {
            notes.push("gravity is zero: every configuration has zero gravity torque".into());
        }
        if let Some(a) = &self.aligned {
            notes.push(a.to_string());
        }
        notes
    }
}

impl From<ArmFile> for LoadedArm {
    fn from(f: ArmFile) -> Self {
        Self {
            chain: f.chain,
            origin: f.origin,
            format: ArmFormat::Toml,
            convention: Some(f.convention),
            dh: f.dh,
            urdf: None,
            warnings: Vec::new(),
            aligned: None,
        }
    }
}

impl From<UrdfArm> for LoadedArm {
    fn from(u: UrdfArm) -> Self {
        let n = u.chain.dof();
        Self {
            chain: u.chain,
            origin: u.origin,
            format: ArmFormat::Urdf,
            convention: None,
            dh: vec![None; n],
            urdf: Some(UrdfDetails {
                root_link: u.root_link,
                tip_link: u.tip_link,
                branch_values: u.branch_values,
            }),
            warnings: u.warnings,
            aligned: None,
        }
    }
}

/// Why [`load`] found no arm.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum LoadError {
    /// A TOML arm file is wrong.
    #[error(transparent)]
    ArmFile(#[from] ArmFileError),
    /// A URDF file is wrong.
    #[error(transparent)]
    Urdf(#[from] UrdfError),
    /// Neither a file nor an embedded arm.
    #[error("no arm file or embedded arm called {name:?}; the embedded arms are {}", known.join(", "))]
    UnknownArm {
        /// The name given.
        name: String,
        /// The embedded arms.
        known: Vec<&'static str>,
    },
    /// A tip link or branch values were given for an arm that is not a URDF file.
    #[error("{origin}: a tip link and branch joint values apply to URDF arms only")]
    UrdfOptionsForToml {
        /// The arm.
        origin: String,
    },
    /// The gravity given is not valid.
    #[error(transparent)]
    Model(#[from] ModelError),
}

/// How many leading bytes are read to tell XML from TOML.
const SNIFF_BYTES: u64 = 512;

/// Whether `path` holds a URDF file: by extension (`.urdf`, `.xml`, `.xacro`; `.toml` is never
/// URDF), else by content (XML starts with `<` after whitespace or a byte-order mark).
fn is_urdf(path: &Path) -> bool {
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase());
    match ext.as_deref() {
        Some("urdf" | "xml" | "xacro") => return true,
        Some("toml") => return false,
        _ => {}
    }
    // Sniff only regular files: opening a FIFO would wait for a writer.
    if !path.is_file() {
        return false;
    }
    let mut head = Vec::new();
    let read = std::fs::File::open(path)
        .and_then(|f| f.take(SNIFF_BYTES).read_to_end(&mut head))
        .is_ok();
    read && head
        .iter()
        .copied()
        .find(|c| !c.is_ascii_whitespace() && ![0xEF, 0xBB, 0xBF].contains(c))
        == Some(b'<')
}

/// Loads the arm named by `source`: an existing file (URDF by extension or content, else TOML),
/// else an embedded arm ([`embedded::names`]). A `source` that looks like a path (it names an
/// existing entry, contains a path separator, or ends in `.toml` or `.urdf`) and is not a file
/// is reported as a file error.
///
/// ```
/// use freeswing_model::{LoadOptions, load};
/// let arm = load("paper-planar", &LoadOptions::default())?;
/// assert_eq!(arm.chain.dof(), 3);
/// assert!(load("no/such/arm.toml", &LoadOptions::default()).is_err());
/// # Ok::<(), freeswing_model::LoadError>(())
/// ```
pub fn load(source: &str, opts: &LoadOptions) -> Result<LoadedArm, LoadError> {
    let path = Path::new(source);
    let embedded_arm = embedded::load_file(source);
    let looks_like_path = path.exists()
        || source.contains(std::path::MAIN_SEPARATOR)
        || [".toml", ".urdf", ".xml"]
            .iter()
            .any(|e| source.ends_with(e));
    let mut loaded: LoadedArm = if path.is_file() || (looks_like_path && embedded_arm.is_none()) {
        // A file, or a path whose loader says what is wrong with it.
        if is_urdf(path) {
            let urdf = UrdfOptions {
                tip: opts.tip.clone(),
                branch_q: opts.branch_q.clone(),
                gravity: opts.gravity,
                freeze_mimic: opts.freeze_mimic,
            };
            return Ok(aligned(load_urdf_file(path, &urdf)?.into(), opts));
        }
        load_arm_file(path)?.into()
    } else if let Some(r) = embedded_arm {
        r?.into()
    } else {
        return Err(LoadError::UnknownArm {
            name: source.into(),
            known: embedded::names().collect(),
        });
    };
    if opts.has_urdf_options() {
        return Err(LoadError::UrdfOptionsForToml {
            origin: loaded.origin,
        });
    }
    if let Some(g) = opts.gravity {
        loaded.chain = loaded.chain.with_gravity(g)?;
    }
    Ok(aligned(loaded, opts))
}

/// `loaded` with gravity turned onto a base joint whose torque is negligible, unless the exact
/// model was asked for ([`Chain::aligned_gravity`]).
fn aligned(mut loaded: LoadedArm, opts: &LoadOptions) -> LoadedArm {
    if !opts.exact_torque
        && let Some((chain, how)) = loaded.chain.aligned_gravity()
    {
        loaded.chain = chain;
        loaded.aligned = Some(how);
    }
    loaded
}
