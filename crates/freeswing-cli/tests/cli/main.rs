//! The integration tests of `freeswing-cli`, one binary: a module per subject.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;
mod hostile;
mod info;
mod planar;
mod regions;
mod report;
mod torque;
mod trace;
mod urdf;
mod workspace;
