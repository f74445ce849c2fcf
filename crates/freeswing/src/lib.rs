//! # freeswing
//!
//! Workspaces of robot arms after a free-swinging joint failure (English & Maciejewski). This
//! facade crate re-exports the layers so that one dependency gives the whole toolkit; the
//! `freeswing` binary is the command-line tool built on it.
//!
//! ```
//! let arm = freeswing::model::embedded::load("paper-planar").unwrap();
//! assert_eq!(arm.dof(), 3);
//! ```

pub mod picture;

pub use freeswing_gravity as gravity;
pub use freeswing_model as model;
pub use freeswing_polyroot as polyroot;
pub use freeswing_regions as regions;
pub use freeswing_trace as trace;
