//! The rests layer's error type: its own refusals and the errors of the layers beneath it.

use crate::planar::PlanarError;
use freeswing_gravity::GravityError;
use freeswing_model::ModelError;
use freeswing_polyroot::homotopy::HomotopyError;
use freeswing_polyroot::interval_search::SearchError;

/// The largest coordinate magnitude of a point a solve accepts, in multiples of the larger of
/// the arm's length scale ([`freeswing_model::Chain::length_scale`]) and one metre: farther than
/// this no rest can reach and squared distances would lose every digit.
pub const MAX_POINT_SCALE: f64 = 1e6;

/// Why the rests at a point could not be found.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RestsError {
    /// A model error (a configuration of the wrong length, a bad joint).
    #[error(transparent)]
    Model(#[from] ModelError),
    /// A gravity or boundary-specifier error (for example its SVD did not converge).
    #[error(transparent)]
    Gravity(#[from] GravityError),
    /// From the polynomial method.
    #[error(transparent)]
    Planar(#[from] PlanarError),
    /// From the homotopy solver.
    #[error(transparent)]
    Homotopy(#[from] HomotopyError),
    /// From the interval search.
    #[error(transparent)]
    Search(#[from] SearchError),
    /// A point with the wrong number of coordinates for the arm's task space.
    #[error("the point needs {expected} coordinates for this arm's task space, got {got}")]
    PointDimension {
        /// Task-space dimension.
        expected: usize,
        /// Coordinates given.
        got: usize,
    },
    /// A point coordinate that is NaN or infinite.
    #[error("the point {point:?} is not finite")]
    NonFinitePoint {
        /// The coordinates given.
        point: Vec<f64>,
    },
    /// A point farther from the base than [`MAX_POINT_SCALE`] times the larger of the arm's
    /// length scale and one metre.
    #[error(
        "the point {point:?} is too far out: its coordinates must be at most {bound:e} m in magnitude ({:e} times the larger of this arm's length scale and 1 m)",
        MAX_POINT_SCALE
    )]
    PointTooFar {
        /// The coordinates given.
        point: Vec<f64>,
        /// The largest magnitude accepted.
        bound: f64,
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
