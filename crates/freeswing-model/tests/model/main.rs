//! The integration tests of `freeswing-model`, one binary: a module per subject.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod arm_files;
mod kinematics;
mod urdf;
