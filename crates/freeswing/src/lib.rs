//! # freeswing
//!
//! Workspaces of robot arms after a free-swinging joint failure (English & Maciejewski, "Robotic
//! Workspaces after a Free-Swinging Failure"): if one joint loses its actuator torque and swings
//! freely under gravity, what can the arm still reach, and in which configurations?
//!
//! This facade is the library an embedder depends on: it re-exports the layers ([`model`],
//! [`gravity`], [`polyroot`], [`rests`], [`trace`], [`regions`], [`workspace`]), brings the
//! everyday types to the top level, adds the few calls that combine layers ([`map`], [`regions_of`], [`solve_at`]), one
//! [`Error`] for `?` across all of them, and [`picture`]s (SVG and PNG). The `freeswing`
//! command-line tool is a thin layer over it (the `freeswing-cli` package).
//!
//! ```
//! use freeswing::{Failure, LoadOptions, MethodChoice, load, solve_at};
//! let arm = load("paper-planar", &LoadOptions::default())?;
//! let failure = Failure::from_number(&arm.chain, 2)?;
//! let found = solve_at(&failure, &[0.41, -1.01], MethodChoice::Automatic, &Default::default())?;
//! // docs/conventions.md: two stable configurations at (0.41, -1.01), found by the paper's polynomial.
//! assert_eq!(found.stable_count(), 2);
//! assert_eq!(found.method.as_str(), "polyroot");
//! # Ok::<(), freeswing::Error>(())
//! ```

mod analysis;
pub mod documents;
mod error;
mod files;
pub mod picture;
pub mod task;

pub use freeswing_gravity as gravity;
pub use freeswing_model as model;
pub use freeswing_polyroot as polyroot;
pub use freeswing_regions as regions;
pub use freeswing_rests as rests;
pub use freeswing_trace as trace;
pub use freeswing_workspace as workspace;

/// The linear-algebra crate whose types the API returns, re-exported so that callers use the
/// matching version.
pub use freeswing_model::nalgebra;

pub use analysis::{
    Annulus, MAP_STARTS, MapOptions, RegionsOptions, Stage, count_map, default_map_grid,
    gravity_rows, healthy_annulus, map, regions_of, solve_at,
};
pub use error::Error;
pub use files::{temporary_sibling, write_whole};
pub use freeswing_gravity::{FailureWorkspace, GravityWorkspace, Stability};
pub use freeswing_model::{
    Chain, Failure, FailureMode, JacobianRows, JointIndex, Level, LimitPolicy, LoadOptions,
    LoadedArm, RestKind, Vec3, load,
};
pub use freeswing_regions::{Grid, RegionOptions, Regions, SolutionMap};
pub use freeswing_rests::{Method, MethodChoice, PointSolutions, PointSolver, SolveOptions};
pub use freeswing_trace::{Plane, ProgressFn, Trace, TraceOptions};
pub use freeswing_workspace::{Label, LabelGrid, Workspace, WorkspaceOptions};
