//! The trace layer's error type: its own refusals and the errors of the layers beneath it.

use freeswing_gravity::GravityError;
use freeswing_model::{LoadError, ModelError};

/// Why a trace, a solve or a continuation could not run.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum TraceError {
    /// A model error (a configuration of the wrong length, a bad joint).
    #[error(transparent)]
    Model(#[from] ModelError),
    /// A gravity or boundary-specifier error (for example its SVD did not converge).
    #[error(transparent)]
    Gravity(#[from] GravityError),
    /// The arm could not be loaded.
    #[error(transparent)]
    Load(#[from] LoadError),
    /// A slice plane whose normal is zero or not finite, or whose offset is not finite.
    #[error("{}", bad_plane(normal, *offset))]
    BadPlane {
        /// The normal given.
        normal: [f64; 3],
        /// The offset given.
        offset: f64,
    },
    /// Gravity puts no torque on the failed joint in any configuration
    /// (`Failure::bears_no_torque`): every configuration is a neutral rest, and no curve of the
    /// failure bounds anything.
    #[error(
        "joint {joint} bears no gravity torque in any configuration (the masses after it lie on its axis): every configuration is a neutral rest, nothing is stable, and the post-failure workspace is the healthy arm's; there is no boundary to trace"
    )]
    NoTorque {
        /// The failed joint, numbered from 1.
        joint: usize,
    },
    /// A spatial arm's boundary is a surface: it is traced in a slice plane.
    #[error("a spatial arm's boundary is a surface: give a slice plane (eq. 48)")]
    SliceRequired,
    /// A planar arm's boundary lies in its plane: it takes no slice.
    #[error("a planar arm's boundary lies in its plane: it takes no slice plane")]
    SliceNotAllowed,
    /// Too few joints for a curve in this task space.
    #[error("{dof} joints cannot trace a curve in a {task_dim}-dimensional task space{}", if *sliced { " with a slice plane" } else { "" })]
    TooFewJoints {
        /// Joints of the arm.
        dof: usize,
        /// Task-space dimension.
        task_dim: usize,
        /// Whether a slice plane adds an equation.
        sliced: bool,
    },
    /// An option out of its range.
    #[error("{option}: {problem}")]
    BadOption {
        /// The option's name.
        option: &'static str,
        /// What is wrong with its value.
        problem: freeswing_model::OptionProblem,
    },
}

/// [`TraceError::BadPlane`]'s words: what is wrong with the plane, named.
fn bad_plane(normal: &[f64; 3], offset: f64) -> String {
    if normal.iter().all(|v| *v == 0.0) {
        format!(
            "a slice plane's normal is zero (0, 0, 0): it needs a direction, as in 0,0,1,{offset} for z = {offset}"
        )
    } else if normal.iter().any(|v| !v.is_finite()) {
        format!("a slice plane's normal {normal:?} is not finite")
    } else if !offset.is_finite() {
        format!("a slice plane's offset {offset} is not finite")
    } else {
        format!(
            "a slice plane's normal {normal:?} is too small or too large to scale to unit length"
        )
    }
}
