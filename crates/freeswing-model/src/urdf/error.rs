//! Errors of URDF loading.

use crate::error::ModelError;
use std::fmt;

/// What is wrong with a URDF file.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum UrdfProblem {
    /// The file could not be read.
    #[error("cannot read the file: {0}")]
    Read(String),
    /// The file is larger than [`super::MAX_URDF_BYTES`].
    #[error("the file is {0} bytes; at most {max} are accepted", max = super::MAX_URDF_BYTES)]
    TooLarge(usize),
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
    /// The chain's tip cannot be chosen.
    #[error("{0}")]
    Tip(String),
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
    /// A `--branch-q` value names no branch joint.
    #[error("{0}")]
    BranchValue(String),
    /// urdf-rs refused the file after our checks passed.
    #[error("the URDF parser refused the file: {0}")]
    Parser(String),
    /// The chain built from the file is not valid.
    #[error("{context}{source}")]
    Chain {
        /// The joint names, where known.
        context: String,
        /// The chain validation error.
        source: ModelError,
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

impl std::error::Error for UrdfError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        Some(&*self.problem)
    }
}
