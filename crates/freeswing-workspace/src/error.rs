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
    /// The model refused a configuration (not finite, wrong length).
    #[error(transparent)]
    Model(#[from] ModelError),
}
