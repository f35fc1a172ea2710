//! `hearth scene ...`: check scene files.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Subcommand};
use sim::{load_scene, LoadOptions, SimError};

#[derive(Subcommand)]
pub enum SceneCommand {
    /// Validate scene files: syntax, types, overlaps, settling, a free start and reachable receptacles.
    Check(CheckArgs),
}

#[derive(Args)]
pub struct CheckArgs {
    /// Scene files or folders of them.
    #[arg(required = true)]
    pub paths: Vec<PathBuf>,
    /// Print one JSON object per file instead of text.
    #[arg(long)]
    pub json: bool,
}

pub fn run(cmd: SceneCommand) -> anyhow::Result<ExitCode> {
    match cmd {
        SceneCommand::Check(args) => check(args),
    }
}

fn check(args: CheckArgs) -> anyhow::Result<ExitCode> {
    let files = super::scene_files(&args.paths)?;
    if files.is_empty() {
        anyhow::bail!("no scene files found in {:?}", args.paths);
    }
    let options = LoadOptions::default();
    let mut failed = 0;
    for file in &files {
        match load_scene(file, &options) {
            Ok(scene) => {
                let objects = scene.entities.len();
                if args.json {
                    println!("{}", serde_json::json!({"file": file.display().to_string(), "ok": true, "objects": objects}));
                } else {
                    println!("ok    {}  ({} rooms, {} objects)", file.display(), scene.rooms.len(), objects);
                }
            }
            Err(SimError::Scene(diagnostics)) => {
                failed += 1;
                if args.json {
                    let problems: Vec<String> = diagnostics.iter().map(|d| d.to_string()).collect();
                    println!("{}", serde_json::json!({"file": file.display().to_string(), "ok": false, "problems": problems}));
                } else {
                    println!("FAIL  {}", file.display());
                    for d in &diagnostics {
                        println!("  {d}");
                    }
                }
            }
            Err(e) => return Err(e.into()),
        }
    }
    if !args.json {
        println!("{} of {} scene files passed", files.len() - failed, files.len());
    }
    Ok(if failed == 0 { ExitCode::SUCCESS } else { ExitCode::FAILURE })
}
