//! `hearth play`: step a scene through a list of actions.

use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;

use clap::Args;
use sim::{Action, Env, LoadOptions, StepResult, load_scene};

#[derive(Args)]
pub struct PlayArgs {
    /// The scene file.
    pub scene: PathBuf,
    /// Comma-separated actions, e.g. `MoveAhead,RotateLeft,LookDown,Teleport:1.5:2:90:30`.
    #[arg(long, default_value = "")]
    pub actions: String,
    /// Print each step as a JSON line (the initial state first, as step 0).
    #[arg(long)]
    pub json: bool,
    /// Reset seed.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Write every step's frame as DIR/frame_0000.png (step 0 is the start).
    #[arg(long)]
    pub frames: Option<PathBuf>,
    /// Write the episode as an animated GIF.
    #[arg(long)]
    pub gif: Option<PathBuf>,
    /// Backend: auto, gpu or cpu.
    #[arg(long, default_value = "auto")]
    pub renderer: sim::render::RendererKind,
    /// Environment configuration (agent, physics, render), RON or JSON; see `EnvConfig`.
    #[arg(long)]
    pub config: Option<PathBuf>,
}

pub fn run(args: PlayArgs) -> anyhow::Result<ExitCode> {
    let actions = Action::parse_list(&args.actions)?
        .into_iter()
        .map(load_mask_target)
        .collect::<anyhow::Result<Vec<_>>>()?;
    let scene = Arc::new(load_scene(&args.scene, &LoadOptions::default())?);
    let mut config = super::env_config(args.config.as_deref())?;
    config.render.renderer = args.renderer;
    let mut env = Env::new(config, scene, args.seed)?;
    if let Some(dir) = &args.frames {
        std::fs::create_dir_all(dir).map_err(|e| anyhow::anyhow!("{}: {e}", dir.display()))?;
    }
    let mut gif_frames = Vec::new();
    let mut keep = |env: &mut Env, step: usize| -> anyhow::Result<()> {
        if let Some(frame) = env.frame() {
            let image = sim::output::rgb_image(frame);
            if let Some(dir) = &args.frames {
                sim::output::write_png(&dir.join(format!("frame_{step:04}.png")), &image)?;
            }
            if args.gif.is_some() {
                gif_frames.push(image);
            }
        }
        Ok(())
    };
    keep(&mut env, 0)?;
    let initial = env.observe();
    if args.json {
        println!("{}", serde_json::json!({"step": 0, "metadata": initial}));
    } else {
        let a = &initial.agent;
        println!(
            "scene {}: {} objects; agent at ({:.2}, {:.2}) facing {}°, horizon {}°",
            initial.scene,
            initial.objects.len(),
            a.position.x,
            a.position.z,
            a.rotation_deg,
            a.horizon_deg
        );
    }
    let mut failures = 0;
    for (i, action) in actions.iter().enumerate() {
        let result = env.step(action);
        keep(&mut env, i + 1)?;
        if !result.success {
            failures += 1;
        }
        if args.json {
            println!("{}", serde_json::to_string(&result)?);
        } else {
            print_step(i + 1, &result);
        }
    }
    if let Some(path) = &args.gif {
        sim::output::write_atomic(path, &sim::output::encode_gif(&gif_frames, 40)?)?;
    }
    if !args.json {
        println!("{} actions, {} failed", actions.len(), failures);
        if let Some(dir) = &args.frames {
            println!("wrote {} frames to {}", actions.len() + 1, dir.display());
        }
        if let Some(path) = &args.gif {
            println!("wrote {}", path.display());
        }
    }
    Ok(ExitCode::SUCCESS)
}

fn print_step(n: usize, r: &StepResult) {
    let a = &r.metadata.agent;
    let status = if r.success {
        "ok  ".to_string()
    } else {
        "FAIL".to_string()
    };
    print!(
        "{n:>4}  {:<22} {status}  pos ({:.2}, {:.2})  rot {:>3}°  horizon {:>3}°",
        r.action.to_string(),
        a.position.x,
        a.position.z,
        a.rotation_deg,
        a.horizon_deg
    );
    match &r.error {
        Some(e) => println!("  {e}"),
        None => println!(),
    }
}

/// An interaction whose target names a `.png` file acts on that file's mask (nonzero pixels).
fn load_mask_target(action: Action) -> anyhow::Result<Action> {
    let Some(sim::action::Target::ObjectId(name)) = action.target() else {
        return Ok(action);
    };
    if !name.to_ascii_lowercase().ends_with(".png") {
        return Ok(action);
    }
    let image = sim::output::read_png(std::path::Path::new(name))?;
    let bits: Vec<u8> = image
        .pixels
        .chunks_exact(3)
        .map(|p| u8::from(p.iter().any(|&v| v > 127)))
        .collect();
    let mask = sim::action::Mask::from_bitmap(&bits, image.width, image.height);
    Ok(action
        .with_target(sim::action::Target::Mask(mask))
        .unwrap_or(action))
}
