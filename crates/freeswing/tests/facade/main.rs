//! The integration tests of `freeswing`, one binary: a module per subject.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod hostile;
mod limits;
mod real_arms;
mod task;
mod volumes;
