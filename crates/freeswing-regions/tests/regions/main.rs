//! The integration tests of `freeswing-regions`, one binary: a module per subject.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod maps;
mod regions;
mod traces_against_maps;
