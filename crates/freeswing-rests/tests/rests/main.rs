//! The integration tests of `freeswing-rests`, one binary: a module per subject.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod homotopy;
mod locked;
mod numeric;
mod planar;
mod point_solver;
mod reference_cases;
mod support;
