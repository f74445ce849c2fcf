//! The URDF loader returns Ok or Err for any bytes, never panics or overflows its stack.
#![no_main]

use freeswing_model::{UrdfOptions, parse_urdf};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = parse_urdf(text, "fuzz", &UrdfOptions::default());
        let _ = parse_urdf(
            text,
            "fuzz",
            &UrdfOptions {
                tip: Some("tip".into()),
                ..Default::default()
            },
        );
    }
});
