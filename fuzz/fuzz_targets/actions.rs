//! The action-and-mask interface: arbitrary action lists and masks stepped in a real scene. Every
//! step must return a result (success or a message), never panic, and keep the world sane.
#![no_main]

use std::sync::{Arc, Mutex, OnceLock};

use libfuzzer_sys::fuzz_target;
use sim::action::{Action, Mask, Target, Verb};
use sim::{Env, EnvConfig};

fn env() -> &'static Mutex<Env> {
    static ENV: OnceLock<Mutex<Env>> = OnceLock::new();
    ENV.get_or_init(|| {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/kitchen_1.ron");
        let scene = Arc::new(sim::load_scene(&path, &sim::LoadOptions::default()).expect("the bundled kitchen loads"));
        let mut config = EnvConfig::default();
        config.render.renderer = sim::render::RendererKind::Cpu;
        config.render.threads = 1;
        config.render.width = 64;
        config.render.height = 64;
        Mutex::new(Env::new(config, scene, 0).expect("an environment"))
    })
}

const VERBS: [Verb; 7] = Verb::ALL;

fuzz_target!(|data: &[u8]| {
    let mut env = env().lock().unwrap();
    let scene = env.scene().clone();
    env.reset(scene, data.first().copied().unwrap_or(0) as u64);
    // Bytes: an opcode, then for interactions a mask size and run bytes; or text actions.
    let mut i = 0;
    while i < data.len() && i < 4096 {
        let op = data[i];
        i += 1;
        let action = match op % 16 {
            0 => Action::MoveAhead,
            1 => Action::RotateLeft,
            2 => Action::RotateRight,
            3 => Action::LookUp,
            4 => Action::LookDown,
            5 => Action::MoveBack,
            6 => {
                let text: String = data[i..].iter().take(24).map(|&b| b as char).collect();
                i += 24;
                match Action::parse_list(&text) {
                    Ok(list) => list.into_iter().next().unwrap_or(Action::Done),
                    Err(_) => continue,
                }
            }
            k => {
                let (w, h) = if op & 0x80 != 0 { (64, 64) } else { (data.get(i).copied().unwrap_or(0) as u32, 64) };
                let n = data.get(i).copied().unwrap_or(0) as usize % 8;
                let runs = (0..n)
                    .map(|r| {
                        let b = |o: usize| data.get(i + 1 + r * 3 + o).copied().unwrap_or(0) as u32;
                        [b(0) * 16 + b(1), b(2) * 4]
                    })
                    .collect();
                i += 1 + n * 3;
                Action::interaction(VERBS[(k as usize) % VERBS.len()], Target::Mask(Mask { width: w, height: h, runs }))
            }
        };
        let r = env.step(&action);
        assert!(r.success || r.error.is_some(), "a failed step says why");
        let m = &r.metadata;
        for o in &m.objects {
            assert!(o.position.is_finite(), "{} left the world: {:?}", o.id, o.position);
        }
    }
});
