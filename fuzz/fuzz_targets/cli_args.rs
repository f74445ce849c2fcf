//! Command-line argument parsing: any argument list (the input split at zero bytes) parses to a
//! command or to the usage error a user would see, with every number, angle and slice plane
//! inside it checked, and never panics. Nothing is loaded or written.
#![no_main]

use libfuzzer_sys::fuzz_target;
use std::ffi::OsString;

fuzz_target!(|data: &[u8]| {
    let args = std::iter::once(OsString::from("freeswing")).chain(
        data.split(|b| *b == 0)
            .map(|a| OsString::from(String::from_utf8_lossy(a).into_owned())),
    );
    let _ = freeswing_cli::parse(args);
});
