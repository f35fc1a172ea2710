//! `hearth play`: step a scene through a list of actions.

use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;

use clap::Args;
use sim::{load_scene, Action, Env, EnvConfig, LoadOptions, StepResult};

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
}

pub fn run(args: PlayArgs) -> anyhow::Result<ExitCode> {
    let actions = Action::parse_list(&args.actions)?;
    let scene = Arc::new(load_scene(&args.scene, &LoadOptions::default())?);
    let mut env = Env::new(EnvConfig::default(), scene, args.seed)?;
    let initial = env.metadata();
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
        if !result.success {
            failures += 1;
        }
        if args.json {
            println!("{}", serde_json::to_string(&result)?);
        } else {
            print_step(i + 1, &result);
        }
    }
    if !args.json {
        println!("{} actions, {} failed", actions.len(), failures);
    }
    Ok(ExitCode::SUCCESS)
}

fn print_step(n: usize, r: &StepResult) {
    let a = &r.metadata.agent;
    let status = if r.success { "ok  ".to_string() } else { "FAIL".to_string() };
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
