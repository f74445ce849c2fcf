//! The regions layer's error type: its own refusals and the errors of the layers beneath it.

use crate::grid::GridError;
use freeswing_gravity::GravityError;
use freeswing_model::{LoadError, ModelError};
use freeswing_rests::{PlanarError, RestsError};
use freeswing_trace::TraceError;

/// Why a map, a classification, an arrangement or a point solve could not be made.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RegionsError {
    /// From the tracer or the numeric solver.
    #[error(transparent)]
    Trace(#[from] TraceError),
    /// From a point solve.
    #[error(transparent)]
    Rests(#[from] RestsError),
    /// From the polynomial method.
    #[error(transparent)]
    Planar(#[from] PlanarError),
    /// From the gravity layer.
    #[error(transparent)]
    Gravity(#[from] GravityError),
    /// From the model.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The arm could not be loaded.
    #[error(transparent)]
    Load(#[from] LoadError),
    /// A grid that is not valid.
    #[error(transparent)]
    Grid(#[from] GridError),
    /// A point that cannot be located among the regions ([`crate::Regions::locate`]).
    #[error("the point {point:?} cannot be located: {problem}")]
    BadPoint {
        /// The point given.
        point: Vec<f64>,
        /// What is wrong with it.
        problem: &'static str,
    },
    /// A failure whose counts cannot be mapped.
    #[error("cannot map this failure: {0}")]
    NotMappable(Unmappable),
    /// An arrangement tolerance that is not a positive finite number.
    #[error("the snapping tolerance must be positive and finite, got {0}")]
    BadTolerance(f64),
    /// An arrangement tolerance so small against the coordinates that the vertex grid cannot
    /// index it.
    #[error("the snapping tolerance {tolerance} is too small for coordinates as large as {extent}")]
    ToleranceTooSmall {
        /// The tolerance.
        tolerance: f64,
        /// The largest coordinate magnitude.
        extent: f64,
    },
    /// More segments or crossing tests than the arrangement's budget
    /// ([`crate::arrangement::MAX_SEGMENTS`], [`crate::arrangement::MAX_PAIR_TESTS`]).
    #[error(
        "the traced curves make an arrangement too large to cut into regions ({segments} segments, {pair_tests} crossing tests; the budget is {} and {}): trace fewer or coarser curves",
        crate::arrangement::MAX_SEGMENTS,
        crate::arrangement::MAX_PAIR_TESTS
    )]
    ArrangementTooLarge {
        /// Segments after thinning.
        segments: usize,
        /// Crossing tests made when the budget ran out.
        pair_tests: usize,
    },
    /// The snapped curves still cross without a vertex after every round of intersecting them
    /// again ([`crate::arrangement::SNAP_ROUNDS`]): their faces would not be the slice's regions.
    #[error(
        "the traced curves could not be cut into regions: after {rounds} rounds of snapping within {tolerance:e}, some of them still cross where no vertex joins them"
    )]
    NotPlanar {
        /// Rounds made.
        rounds: usize,
        /// The snapping distance.
        tolerance: f64,
    },
    /// More regions than the classification's budget (`RegionOptions::max_regions`).
    #[error(
        "the traced curves cut the slice into {found} regions, more than the {max} to be counted (the curves may wander: trace fewer kinds, or raise the limit)"
    )]
    TooManyRegions {
        /// Regions found.
        found: usize,
        /// The budget.
        max: usize,
    },
    /// A polyline point that is NaN or infinite.
    #[error("point {point} of polyline {polyline} is not finite")]
    NonFinitePoint {
        /// Which polyline (from 0).
        polyline: usize,
        /// Which point of it (from 0).
        point: usize,
    },
    /// A trace made for another failure than the one being classified.
    #[error(
        "the trace was made for joint {traced} with torque bound {traced_bound}, not for the failure being classified (joint {joint}, bound {bound})"
    )]
    TraceMismatch {
        /// One-based joint of the trace.
        traced: usize,
        /// The trace's torque bound.
        traced_bound: f64,
        /// One-based joint of the failure.
        joint: usize,
        /// The failure's torque bound.
        bound: f64,
    },
    /// A trace made for another arm (another fingerprint) than the failure's.
    #[error(
        "the trace was made for another arm (fingerprint {traced}) than the failure being classified (fingerprint {arm})"
    )]
    TraceOfAnotherArm {
        /// The trace's arm.
        traced: freeswing_model::Fingerprint,
        /// The failure's arm.
        arm: freeswing_model::Fingerprint,
    },
    /// A trace made with limits in force (or ignored) for a failure that ignores (or respects)
    /// them.
    #[error(
        "the trace was made with limits {}, the failure being classified has them {}",
        policy_words(*traced),
        policy_words(*policy)
    )]
    TraceLimitPolicy {
        /// The trace's policy.
        traced: freeswing_model::LimitPolicy,
        /// The failure's.
        policy: freeswing_model::LimitPolicy,
    },
    /// Region counts are counts of rests of a free-swinging joint.
    #[error(
        "regions are counted for a free-swinging joint; joint {joint} still holds |tau| <= {bound}, and its rests at a point form a band, not a count"
    )]
    PartialFailure {
        /// One-based joint number.
        joint: usize,
        /// The torque bound.
        bound: f64,
    },
}

/// "in force" or "ignored".
fn policy_words(p: freeswing_model::LimitPolicy) -> &'static str {
    match p {
        freeswing_model::LimitPolicy::Respect => "in force",
        freeswing_model::LimitPolicy::Ignore => "ignored",
    }
}

/// Why a failure's rests have no count map ([`RegionsError::NotMappable`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum Unmappable {
    /// A spatial arm: its points do not lie in one plane.
    #[error(
        "maps are of planar arms (the base x-y plane); for a spatial arm trace a slice and count its regions"
    )]
    Spatial,
    /// A planar arm of other than three joints: the rests reaching a point are not finitely many.
    #[error(
        "a planar arm with {dof} joints has {} rests reaching a point; a map counts finitely many (three joints)",
        if *dof > 3 { "families of" } else { "no or infinitely many" }
    )]
    Joints {
        /// The arm's joints.
        dof: usize,
    },
}
