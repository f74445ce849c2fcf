//! The TOML arm-file loader returns Ok or Err for any bytes, never panics.
#![no_main]

use freeswing_model::parse_arm;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = parse_arm(text, "fuzz");
    }
});
