//! The integration tests of `freeswing-gravity`, one binary: a module per subject.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod derivatives;
mod paper_arms;
mod pinocchio_reference;
