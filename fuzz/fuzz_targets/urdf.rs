//! The URDF loader on arbitrary text: a clear refusal or a checked model, never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        if let Ok(model) = sim::articulation::ArticulatedModel::from_urdf(text) {
            // A model that loads can be posed at any openness and scale.
            for openness in [0.0, 0.5, 1.0] {
                let _ = model.place(glam::Vec3::ONE, openness);
                let _ = model.place(glam::Vec3::new(0.5, 2.0, 1.0), openness);
            }
        }
    }
});
