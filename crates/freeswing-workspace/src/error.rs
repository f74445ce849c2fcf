//! What can go wrong building a workspace.

use freeswing_model::ModelError;
use thiserror::Error;

/// Why a workspace could not be computed.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum WorkspaceError {
    /// An option is out of range.
    #[error("workspace option `{field}`: {problem}")]
    Option {
        /// The option.
        field: &'static str,
        /// What is wrong with it.
        problem: String,
    },
    /// The grid would have more cells than [`crate::MAX_CELLS`].
    #[error(
        "the grid would have {cells} cells ({dims:?}), more than {max}: choose a coarser resolution or smaller bounds"
    )]
    TooManyCells {
        /// Cells per axis.
        dims: [usize; 3],
        /// Their product.
        cells: u128,
        /// The bound.
        max: usize,
    },
    /// A joint has no finite range to sample.
    #[error(
        "joint {joint} is prismatic without limits: the workspace needs a range to sample every joint over"
    )]
    UnboundedJoint {
        /// The joint, numbered from 1.
        joint: usize,
    },
    /// Parts to merge that were not computed for one arm, policy, failure and options.
    #[error("part {part}/{count} was computed for {field} than the merge")]
    PartMismatch {
        /// The part's index (from 1).
        part: usize,
        /// The part count.
        count: usize,
        /// What differs.
        field: crate::PartField,
    },
    /// Parts that do not make one whole.
    #[error("parts: {0}")]
    Parts(#[from] PartsError),
    /// The model refused a configuration (not finite, wrong length).
    #[error(transparent)]
    Model(#[from] ModelError),
}

/// Why a set of parts does not make one report or workspace ([`crate::merge`],
/// [`crate::merge_workspace`]).
#[derive(Clone, Debug, PartialEq, Eq, Error)]
#[non_exhaustive]
pub enum PartsError {
    /// No part at all.
    #[error("no parts given")]
    Empty,
    /// A part of another count than the first.
    #[error("part {index}/{count} beside parts of {expected}")]
    OtherCount {
        /// The part's index (from 1).
        index: usize,
        /// Its count.
        count: usize,
        /// The first part's count.
        expected: usize,
    },
    /// A part no file gave.
    #[error("part {index} of {count} is missing ({given} of {count} parts given)")]
    Missing {
        /// The missing part's index (from 1).
        index: usize,
        /// The count.
        count: usize,
        /// How many parts were given.
        given: usize,
    },
    /// A part given twice.
    #[error("part {index} of {count} is repeated")]
    Repeated {
        /// The part's index (from 1).
        index: usize,
        /// The count.
        count: usize,
    },
    /// A report's part whose lines are not those of its joints.
    #[error("part {index}/{count} should hold joints {expected:?}{}; it holds {got:?}{}",
        if *index == 1 { " and the healthy arm" } else { "" },
        if *healthy { " and a healthy arm" } else { "" })]
    Joints {
        /// The part's index (from 1).
        index: usize,
        /// The count.
        count: usize,
        /// The joints its shard computes ([`crate::Shard::joints`]).
        expected: Vec<usize>,
        /// The joints it holds.
        got: Vec<usize>,
        /// Whether it holds a healthy line (part 1 only should).
        healthy: bool,
    },
    /// A workspace's part of another joint's failure.
    #[error("part {index}/{count} is of joint {got}'s failure, not joint {expected}'s")]
    OtherJoint {
        /// The part's index (from 1).
        index: usize,
        /// The count.
        count: usize,
        /// The merge's failed joint (from 1).
        expected: usize,
        /// The part's.
        got: usize,
    },
}
