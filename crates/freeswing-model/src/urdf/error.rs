//! Errors of URDF loading.

use crate::error::ModelError;
use std::fmt;

/// Something a user should know about how a URDF file became a chain; the chain is still built.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum UrdfWarning {
    /// A mimic joint off the chain follows a joint on the chain; asked to freeze it
    /// ([`super::UrdfOptions::freeze_mimic`]), it is lumped at its value with the master at 0,
    /// not coupled.
    MimicOfChainJoint {
        /// The mimic joint.
        joint: String,
        /// Its master on the chain.
        master: String,
    },
    /// A branch joint value was moved into the joint's limits.
    BranchValueClamped {
        /// The branch joint.
        joint: String,
        /// The value asked for (given, mimic-derived or the default 0).
        value: f64,
        /// The joint's limits.
        limits: (f64, f64),
        /// The value used.
        clamped: f64,
    },
    /// A branch joint that is not a one-degree-of-freedom joint was lumped at its zero pose.
    BranchAtZeroPose {
        /// The branch joint.
        joint: String,
        /// Its URDF type.
        kind: String,
    },
    /// A link has no `<inertial>`: it is massless.
    NoInertial {
        /// The link.
        link: String,
    },
    /// A link's inertia tensor is not physical (gravity torques do not use it).
    UnphysicalInertia {
        /// The link.
        link: String,
        /// What is wrong with it.
        reason: String,
    },
    /// The lumped inertia of a body was not physical and was dropped (masses and centres of mass
    /// are kept).
    LumpedInertiaDropped {
        /// The chain joint moving the body.
        joint: String,
        /// What is wrong with it.
        reason: String,
    },
    /// A chain joint has no `<limit>`: treated as unlimited.
    NoLimit {
        /// The joint.
        joint: String,
    },
    /// A `<texture>` without a `filename` (ignored, as urdfdom and Pinocchio do: appearance
    /// plays no part in gravity torques).
    TextureWithoutFile {
        /// Its line.
        line: usize,
    },
}

impl fmt::Display for UrdfWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            UrdfWarning::MimicOfChainJoint { joint, master } => write!(
                f,
                "mimic joint `{joint}` follows `{master}` on the chain; lumped with `{master}` at 0"
            ),
            UrdfWarning::BranchValueClamped {
                joint,
                value,
                limits: (lo, hi),
                clamped,
            } => write!(
                f,
                "branch joint `{joint}`: value {value} clamped into its limits [{lo}, {hi}] to {clamped}"
            ),
            UrdfWarning::BranchAtZeroPose { joint, kind } => {
                write!(f, "branch joint `{joint}` ({kind}) lumped at its zero pose")
            }
            UrdfWarning::NoInertial { link } => {
                write!(f, "link `{link}` has no <inertial>: massless")
            }
            UrdfWarning::UnphysicalInertia { link, reason } => write!(f, "link `{link}`: {reason}"),
            UrdfWarning::LumpedInertiaDropped { joint, reason } => write!(
                f,
                "lumped inertia of the body moved by `{joint}` dropped: {reason}"
            ),
            UrdfWarning::NoLimit { joint } => {
                write!(f, "joint `{joint}` has no <limit>: treated as unlimited")
            }
            UrdfWarning::TextureWithoutFile { line } => write!(
                f,
                "line {line}: a <texture> without a filename, ignored (appearance plays no part)"
            ),
        }
    }
}

/// A list of names for a message: the first few, then how many more.
pub(crate) fn name_list(names: &[String]) -> String {
    const SHOWN: usize = 12;
    let mut s = names
        .iter()
        .take(SHOWN)
        .map(|n| format!("`{n}`"))
        .collect::<Vec<_>>()
        .join(", ");
    if names.len() > SHOWN {
        s.push_str(&format!(" and {} more", names.len() - SHOWN));
    }
    s
}

/// What is wrong with a URDF file.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum UrdfProblem {
    /// The file could not be read.
    #[error("cannot read the file: {message}")]
    Read {
        /// The kind of I/O error.
        kind: std::io::ErrorKind,
        /// The I/O error's message.
        message: String,
    },
    /// The file is larger than [`super::MAX_URDF_BYTES`].
    #[error("the file is larger than the {max} bytes accepted", max = super::MAX_URDF_BYTES)]
    TooLarge,
    /// Not a regular file (a FIFO, a device, a directory).
    #[error("not a regular file; a URDF is read from a regular file")]
    NotAFile,
    /// A xacro file: a macro language that expands into URDF.
    #[error(
        "a .xacro file is a macro file, not URDF: expand it first (`xacro model.urdf.xacro > model.urdf`)"
    )]
    Xacro,
    /// Not well-formed XML.
    #[error("not well-formed XML: {0}")]
    Xml(String),
    /// Elements nested deeper than [`super::MAX_URDF_DEPTH`].
    #[error("elements are nested {0} deep; at most {max} levels are accepted", max = super::MAX_URDF_DEPTH)]
    TooDeep(usize),
    /// The root element is not `<robot>`.
    #[error("the root element is <{0}>, not <robot>")]
    NotRobot(String),
    /// A required attribute is missing.
    #[error("{element}: missing attribute `{attribute}`")]
    MissingAttribute {
        /// The element, e.g. ``joint `elbow` <origin>``.
        element: String,
        /// The attribute name.
        attribute: String,
    },
    /// A required child element is missing.
    #[error("{element}: missing <{child}>")]
    MissingElement {
        /// The element.
        element: String,
        /// The missing child's tag.
        child: String,
    },
    /// An attribute is not the numbers it should be.
    #[error("{element}: attribute `{attribute}` = {value:?}: {problem}")]
    BadNumber {
        /// The element.
        element: String,
        /// The attribute name.
        attribute: String,
        /// The attribute's text.
        value: String,
        /// What is wrong (not a number, not finite, wrong count).
        problem: String,
    },
    /// A link mass is negative.
    #[error("link `{link}`: mass {mass} is negative")]
    NegativeMass {
        /// The link.
        link: String,
        /// The mass.
        mass: f64,
    },
    /// A joint axis has zero length.
    #[error("joint `{0}`: the axis has zero length")]
    ZeroAxis(String),
    /// A joint's lower limit is above its upper limit.
    #[error("joint `{joint}`: lower limit {lower} is above upper limit {upper}")]
    LimitsReversed {
        /// The joint.
        joint: String,
        /// Lower limit.
        lower: f64,
        /// Upper limit.
        upper: f64,
    },
    /// An unknown joint type.
    #[error(
        "joint `{joint}`: unknown type {kind:?} (revolute, continuous, prismatic, fixed, floating, planar, spherical)"
    )]
    UnknownJointType {
        /// The joint.
        joint: String,
        /// The type given.
        kind: String,
    },
    /// Two links or two joints share a name.
    #[error("two {what}s are named `{name}`")]
    DuplicateName {
        /// "link" or "joint".
        what: &'static str,
        /// The name.
        name: String,
    },
    /// A joint names a link that does not exist.
    #[error("joint `{joint}`: its {role} link `{link}` does not exist")]
    MissingLink {
        /// The joint.
        joint: String,
        /// "parent" or "child".
        role: &'static str,
        /// The missing link.
        link: String,
    },
    /// A link is the child of two joints.
    #[error(
        "link `{link}` is the child of two joints, `{first}` and `{second}`: the model must be a tree"
    )]
    TwoParents {
        /// The link.
        link: String,
        /// One joint.
        first: String,
        /// The other.
        second: String,
    },
    /// The joints form a cycle.
    #[error("the joints form a cycle through links {0}")]
    Cycle(String),
    /// More than one link has no parent.
    #[error("{0} links have no parent ({1}): a robot has one root")]
    SeveralRoots(usize, String),
    /// There are no links.
    #[error("the robot has no links")]
    NoLinks,
    /// The tip link asked for does not exist.
    #[error("the tip link `{tip}` does not exist; links: {}", name_list(links))]
    TipNotFound {
        /// The link asked for.
        tip: String,
        /// The robot's links.
        links: Vec<String>,
    },
    /// No tip link was given and the robot has several leaves.
    #[error("the robot has {} leaf links ({}): name the chain's tip link", leaves.len(), name_list(leaves))]
    SeveralLeaves {
        /// The leaf links.
        leaves: Vec<String>,
    },
    /// A mimic joint off the chain follows a joint on it: its links would move with the
    /// master, which the rigid-link model cannot represent.
    #[error(
        "line {line}: joint `{joint}` mimics `{master}`, which is on the chain, so its links move with `{master}`; the chain's rigid links cannot follow that. Freeze it at the value it has with `{master}` at 0 (the option `freeze_mimic`), give it a value (`branch_q`: {joint} = a value), or end the chain before it (`tip`)"
    )]
    MimicOfChainJoint {
        /// The mimic joint.
        joint: String,
        /// Its master on the chain.
        master: String,
        /// The mimic joint's line.
        line: usize,
    },
    /// A joint on the analysed chain cannot be part of a serial chain.
    #[error(
        "joint `{joint}` on the chain is {what}; only revolute, continuous, prismatic and fixed joints can be on the analysed chain"
    )]
    UnsupportedOnChain {
        /// The joint.
        joint: String,
        /// What it is ("a floating joint", "a mimic joint", ...).
        what: String,
    },
    /// More movable joints between the root and the tip than a chain may have.
    #[error("more than {max} movable joints lie between the root and the tip `{tip}`", max = crate::MAX_JOINTS)]
    TooManyJoints {
        /// The tip link.
        tip: String,
    },
    /// No movable joint lies between the root and the tip.
    #[error(
        "no revolute, continuous or prismatic joint lies between the root `{root}` and the tip `{tip}`"
    )]
    NoMovableJoint {
        /// The root link.
        root: String,
        /// The tip link.
        tip: String,
    },
    /// A branch value names no joint of the robot.
    #[error("a branch value names `{0}`, which is no joint of this robot")]
    UnknownBranchJoint(String),
    /// A branch value names a joint that takes none.
    #[error(
        "a branch value names `{joint}`, which is {why}: only movable joints off the analysed chain take branch values"
    )]
    NotABranchJoint {
        /// The joint.
        joint: String,
        /// Why it takes no value.
        why: &'static str,
    },
    /// A branch value is not finite.
    #[error("the branch value of `{joint}` is {value}: it must be finite")]
    NonFiniteBranchValue {
        /// The joint.
        joint: String,
        /// The value.
        value: f64,
    },
    /// urdf-rs refused the file after our checks passed.
    #[error("the URDF parser refused the file: {0}")]
    Parser(String),
    /// The chain built from the file is not valid.
    #[error("{context}{error}")]
    Chain {
        /// The joint names, where known.
        context: String,
        /// The chain validation error.
        error: ModelError,
    },
}

/// Why a URDF file could not be turned into a chain: the file, the position where known, and
/// the problem.
#[derive(Debug, Clone, PartialEq)]
pub struct UrdfError {
    /// Where the file came from.
    pub origin: String,
    /// One-based line, where known.
    pub line: Option<usize>,
    /// One-based column, where known.
    pub column: Option<usize>,
    /// What is wrong (boxed to keep `Result`s small).
    pub problem: Box<UrdfProblem>,
}

impl UrdfError {
    pub(crate) fn new(origin: &str, problem: UrdfProblem) -> Self {
        Self {
            origin: origin.into(),
            line: None,
            column: None,
            problem: Box::new(problem),
        }
    }

    pub(crate) fn at(origin: &str, pos: Option<(usize, usize)>, problem: UrdfProblem) -> Self {
        Self {
            origin: origin.into(),
            line: pos.map(|p| p.0),
            column: pos.map(|p| p.1),
            problem: Box::new(problem),
        }
    }
}

impl fmt::Display for UrdfError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.origin)?;
        if let Some(l) = self.line {
            write!(f, ":{l}")?;
            if let Some(c) = self.column {
                write!(f, ":{c}")?;
            }
        }
        write!(f, ": {}", self.problem)
    }
}

/// The message prints the problem; it is not repeated as a `source()`.
impl std::error::Error for UrdfError {}
