//! The gravity layer's error type: its own failures and those of the model beneath it, so that one
//! `?` serves a caller that loads an arm and evaluates the boundary specifier.

use freeswing_model::{LoadError, ModelError};

/// Why a gravity quantity or the boundary specifier could not be evaluated.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum GravityError {
    /// A joint index or configuration problem.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The arm could not be loaded.
    #[error(transparent)]
    Load(#[from] LoadError),
    /// The arm has too few joints for its task space.
    #[error(
        "the arm has {dof} joints but the task space has {task_dim} dimensions: the augmented Jacobian ({rows} x {dof}) never has full row rank, so every zero-torque configuration lies on the boundary",
        rows = task_dim + 1
    )]
    TooFewJoints {
        /// Number of joints.
        dof: usize,
        /// Task-space dimension `m`.
        task_dim: usize,
    },
    /// The Jacobi sweeps for the smallest singular value did not converge.
    #[error("the singular value decomposition of the augmented Jacobian did not converge")]
    SvdFailed,
}
