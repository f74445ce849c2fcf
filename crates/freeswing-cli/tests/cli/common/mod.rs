//! Helpers shared by the command-line tests.
#![allow(dead_code, clippy::expect_used)]

use std::path::PathBuf;
use std::process::{Command, Output};

/// Runs the `freeswing` binary with `args`.
pub(crate) fn freeswing(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_freeswing"))
        .args(args)
        .output()
        .expect("run freeswing")
}

/// A path under the workspace's `fixtures/`.
pub(crate) fn fixture(rel: &str) -> String {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures")
        .join(rel)
        .display()
        .to_string()
}

/// A path in a per-process scratch directory (`tag` keeps test files apart).
pub(crate) fn tmp(tag: &str, name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("freeswing-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("scratch directory");
    dir.join(name)
}

/// Runs the `freeswing` binary with `args`, requires success, and parses its stdout as JSON.
pub(crate) fn json_of(args: &[&str]) -> serde_json::Value {
    let out = freeswing(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("JSON on stdout")
}
