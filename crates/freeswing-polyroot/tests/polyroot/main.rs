//! The integration tests of `freeswing-polyroot`, one binary: a module per subject.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod roots;
