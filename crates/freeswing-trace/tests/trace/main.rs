//! The integration tests of `freeswing-trace`, one binary: a module per subject.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod allocations;
mod figures;
mod properties;
