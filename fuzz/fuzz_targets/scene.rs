//! The scene parser and validator on arbitrary text: it must return diagnostics, never panic,
//! hang or exhaust memory.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = sim::load::load_scene_str(text, std::path::Path::new("fuzz.ron"), &sim::LoadOptions::default());
    }
});
