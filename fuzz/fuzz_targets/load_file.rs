//! The file loaders, through the one loader an application calls: any bytes written to a file
//! (named `.toml`, `.urdf`, `.xacro` or without an extension, as the first byte picks) load to `Ok`
//! or `Err`, never panic, and end in time (run with `-timeout`, and `-max_len` above the default
//! to reach the size caps and the tree walk of large files).
#![no_main]

use freeswing_model::{LoadOptions, load};
use libfuzzer_sys::fuzz_target;
use std::path::PathBuf;

fuzz_target!(|data: &[u8]| {
    let Some((&pick, body)) = data.split_first() else {
        return;
    };
    let ext = ["toml", "urdf", "xacro", ""][usize::from(pick % 4)];
    let dir = std::env::temp_dir().join(format!("freeswing-fuzz-{}", std::process::id()));
    let _ = std::fs::create_dir_all(&dir);
    let path: PathBuf = if ext.is_empty() {
        dir.join("arm")
    } else {
        dir.join(format!("arm.{ext}"))
    };
    if std::fs::write(&path, body).is_err() {
        return;
    }
    let source = path.to_string_lossy().into_owned();
    let _ = load(&source, &LoadOptions::default());
    // The URDF options on whatever the file is.
    let _ = load(
        &source,
        &LoadOptions {
            tip: Some("tool0".into()),
            branch_q: vec![("finger".into(), 0.5)],
            gravity: None,
        },
    );
    let _ = std::fs::remove_file(&path);
});
