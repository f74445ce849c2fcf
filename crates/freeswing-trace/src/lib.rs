//! # freeswing-trace
//!
//! The post-failure workspace boundary of any serial arm, planar or spatial, by predictor-
//! corrector continuation of the curves where `tau_k = alpha` and the boundary specifier vanishes
//! (English & Maciejewski, Sections 3, 4.A.2 and 4.B), and of the curves where a zero-torque
//! configuration changes stability.
//!
//! ```
//! use freeswing_trace::{CurveKind, Problem, TraceOptions, trace};
//! let arm = freeswing_model::embedded::load("paper-planar").unwrap();
//! let problem = Problem {
//!     failed: arm.joint_number(2).unwrap(),
//!     alpha: 0.0,
//!     task: arm.task_rows(),
//!     plane: None,
//! };
//! let opts = TraceOptions { starts: 8, kinds: vec![CurveKind::Fold], ..Default::default() };
//! let t = trace(&arm, &problem, &opts).unwrap();
//! assert!(!t.curves.is_empty());
//! assert!(t.curves.iter().all(|c| c.closed()));
//! ```

mod rng;
mod solve;
mod system;
mod tracer;

pub use rng::Rng;
pub use solve::{
    NumericSolution, NumericSolve, SolveOptions, continue_solution, solve_zero_torque,
};
pub use system::{CurveKind, Plane, Problem};
pub use tracer::{Curve, CurveStatus, Trace, TraceError, TraceOptions, TracePoint, trace};
