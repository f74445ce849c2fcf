//! # freeswing-trace
//!
//! The post-failure workspace boundary of any serial arm, planar or spatial, by predictor-
//! corrector continuation of the curves where `tau_k` sits at its level and the boundary
//! specifier vanishes (English & Maciejewski, Sections 3, 4.A.2 and 4.B), and of the curves where
//! a rest configuration changes stability. The rests at a point (and the numeric solver that
//! seeds nothing here but shares its Newton step and starts) are in `freeswing-rests`.
//!
//! Every entry point takes a [`freeswing_model::Failure`]; spatial arms are traced in a slice
//! [`Plane`] (eq. 48).
//!
//! ```
//! use freeswing_model::{Failure, embedded};
//! use freeswing_trace::{CurveKind, Plane, TraceOptions, trace};
//! let arm = embedded::load("paper-spatial")?;
//! let failure = Failure::from_number(&arm, 1)?;
//! let opts = TraceOptions { starts: 16, kinds: vec![CurveKind::Fold], ..Default::default() };
//! let t = trace(&failure, Some("z=1".parse::<Plane>()?), &opts)?;
//! assert!(!t.curves.is_empty());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod error;
mod extremes;
mod plane;
mod system;
mod tracer;

/// The linear-algebra crate of the model, re-exported so that callers use the matching version.
pub use freeswing_model::nalgebra;

pub use error::TraceError;
pub use extremes::{
    Bound, Extreme, ExtremeOptions, MAX_EXTREME_DIRECTIONS, MAX_EXTREME_ITERATIONS,
    MAX_EXTREME_STARTS, extremes,
};
pub use plane::Plane;
pub use system::{CurveKind, HeldReason, held_reason};
pub use tracer::{
    AtLimit, Curve, CurveStatus, MAX_TRACE_STARTS, MAX_TRACE_STEPS, ProgressFn,
    TRACE_EXTREME_STARTS, Trace, TraceOptions, TracePoint, trace, trace_with_progress,
};
