//! The integration tests of `freeswing-workspace`, one binary: a module per subject.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod checks;
mod documents;
