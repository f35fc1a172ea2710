//! `hearth scene ...`: check scene files.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Subcommand};
use sim::{LoadOptions, SimError, load_scene};

#[derive(Subcommand)]
pub enum SceneCommand {
    /// Validate scene files: syntax, types, overlaps, settling, a free start and reachable
    /// receptacles; warn of objects the agent can never pick up (the file still passes).
    Check(CheckArgs),
    /// Render a scene to rgb.png, depth.png and instances.png (and map.png with --map; a scene
    /// that does not load gets its map alone, its problems outlined in red).
    Render(RenderArgs),
    /// Generate a room from a seed: deterministic, and it passes `scene check`.
    Generate(GenerateArgs),
}

#[derive(Args)]
pub struct GenerateArgs {
    /// Room type: kitchen, living_room, bedroom or bathroom.
    #[arg(long)]
    pub room: String,
    /// Seed; the same seed gives the same bytes.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Output file (.ron).
    #[arg(long)]
    pub out: PathBuf,
}

#[derive(Args)]
pub struct RenderArgs {
    /// The scene file.
    pub scene: PathBuf,
    /// Camera pose `x,z,rotation_deg,horizon_deg`. Default: the scene's agent start.
    #[arg(long, allow_hyphen_values = true)]
    pub pose: Option<String>,
    /// Output folder (created if missing).
    #[arg(long)]
    pub out: PathBuf,
    /// Also write a labelled top-down map (floor, reachable grid, furniture, objects, agent).
    #[arg(long)]
    pub map: bool,
    /// Backend: auto, gpu or cpu.
    #[arg(long, default_value = "auto")]
    pub renderer: sim::render::RendererKind,
    /// Frame width and height in pixels.
    #[arg(long, default_value_t = 300)]
    pub size: u32,
}

#[derive(Args)]
pub struct CheckArgs {
    /// Scene files or folders of them.
    #[arg(required = true)]
    pub paths: Vec<PathBuf>,
    /// Print one JSON object per file instead of text.
    #[arg(long)]
    pub json: bool,
    /// Also check that every task type the scene's room type allows can be sampled and solved
    /// by the expert (up to 12 draws each); slower, a few seconds per scene. `gen` falls back on
    /// these same draws, so a split whose scenes pass never leaves an index without an episode.
    #[arg(long)]
    pub tasks: bool,
}

pub fn run(cmd: SceneCommand) -> anyhow::Result<ExitCode> {
    match cmd {
        SceneCommand::Check(args) => check(args),
        SceneCommand::Render(args) => render(args),
        SceneCommand::Generate(args) => generate(args),
    }
}

fn check(args: CheckArgs) -> anyhow::Result<ExitCode> {
    let files = super::scene_files(&args.paths)?;
    if files.is_empty() && !args.paths.iter().any(|p| super::is_manifest_file(p)) {
        anyhow::bail!("no scene files found in {:?}", args.paths);
    }
    let options = LoadOptions::default();
    let mut failed = 0;
    for file in &files {
        match load_scene(file, &options) {
            Ok(scene) => {
                let objects = scene.entities.len();
                let rooms = scene.rooms.len();
                let scene = std::sync::Arc::new(scene);
                let mut env = sim::Env::new(sim::expert::solvability_config(), scene.clone(), 0)?;
                let warnings: Vec<String> = sim::expert::unreachable_objects(&mut env, &scene)
                    .into_iter()
                    .map(|(i, why)| {
                        format!(
                            "{}: the agent can never pick it up from any reachable pose ({why})",
                            scene.entities[i].label
                        )
                    })
                    .collect();
                let unsolvable = if args.tasks {
                    sim::expert::unsolvable_tasks_and_why(&mut env, &scene)
                } else {
                    Vec::new()
                };
                if !unsolvable.is_empty() {
                    failed += 1;
                    let problems: Vec<String> = unsolvable
                        .iter()
                        .map(|(t, why)| format!("no solvable {t} task: {why}"))
                        .collect();
                    print_failure(file, &problems, args.json);
                } else if args.json {
                    println!(
                        "{}",
                        serde_json::json!({"file": file.display().to_string(), "ok": true, "objects": objects, "warnings": warnings})
                    );
                } else {
                    println!(
                        "ok    {}  ({} rooms, {} objects)",
                        file.display(),
                        rooms,
                        objects
                    );
                }
                if !args.json {
                    for w in &warnings {
                        println!("  warning: {w}");
                    }
                }
            }
            Err(SimError::Scene(diagnostics)) => {
                failed += 1;
                let problems: Vec<String> = diagnostics.iter().map(|d| d.to_string()).collect();
                print_failure(file, &problems, args.json);
            }
            Err(e) => return Err(e.into()),
        }
    }
    // Split manifests are checked too, a folder's splits.ron and manifest files named
    // directly: their rules and that each scene they name loads.
    let mut manifests_failed = 0;
    let manifests: Vec<std::path::PathBuf> = args
        .paths
        .iter()
        .filter_map(|p| {
            if p.is_dir() {
                Some(p.join("splits.ron")).filter(|m| m.is_file())
            } else {
                Some(p.clone()).filter(|m| super::is_manifest_file(m))
            }
        })
        .collect();
    for manifest in manifests {
        let outcome = sim::splits::Splits::load(&manifest).and_then(|splits| {
            let mut sizes = Vec::new();
            for name in splits.names() {
                for r in splits.scenes(name) {
                    splits
                        .load_scene(r, &options)
                        .map_err(|e| sim::SimError::Config(format!("{name}: {}: {e}", r.name())))?;
                }
                sizes.push((name.to_string(), splits.scenes(name).len()));
            }
            Ok(sizes)
        });
        match outcome {
            Ok(sizes) if !args.json => {
                let count: usize = sizes.iter().map(|(_, n)| n).sum();
                let each: Vec<String> = sizes.iter().map(|(s, n)| format!("{s} {n}")).collect();
                println!(
                    "ok    {}  ({count} scenes in {} split{}: {})",
                    manifest.display(),
                    sizes.len(),
                    if sizes.len() == 1 { "" } else { "s" },
                    each.join(", ")
                )
            }
            Ok(sizes) => println!(
                "{}",
                serde_json::json!({
                    "file": manifest.display().to_string(),
                    "ok": true,
                    "scenes": sizes.iter().map(|(_, n)| n).sum::<usize>(),
                    "splits": sizes.iter().cloned().collect::<std::collections::BTreeMap<_, _>>(),
                })
            ),
            Err(e) => {
                manifests_failed += 1;
                if args.json {
                    println!(
                        "{}",
                        serde_json::json!({"file": manifest.display().to_string(), "ok": false, "problems": [e.to_string()]})
                    );
                } else {
                    println!("FAIL  {}\n  {e}", manifest.display());
                }
            }
        }
    }
    if !args.json && !files.is_empty() {
        println!(
            "{} of {} scene files passed",
            files.len() - failed,
            files.len()
        );
    }
    Ok(if failed == 0 && manifests_failed == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    })
}

/// Reports a file that failed `scene check`: a JSON object, or `FAIL` and one problem per line.
fn print_failure(file: &std::path::Path, problems: &[String], json: bool) {
    if json {
        println!(
            "{}",
            serde_json::json!({"file": file.display().to_string(), "ok": false, "problems": problems})
        );
    } else {
        println!("FAIL  {}", file.display());
        for p in problems {
            println!("  {p}");
        }
    }
}

/// Parses `x,z,rotation_deg,horizon_deg`.
pub fn parse_pose(text: &str) -> anyhow::Result<sim::Action> {
    let v: Vec<f32> = text
        .split(',')
        .map(|p| {
            p.trim()
                .parse::<f32>()
                .map_err(|_| anyhow::anyhow!("--pose {text:?}: {p:?} is not a number"))
        })
        .collect::<anyhow::Result<_>>()?;
    if v.len() != 4 {
        anyhow::bail!("--pose {text:?}: expected x,z,rotation_deg,horizon_deg");
    }
    Ok(sim::Action::Teleport {
        x: v[0],
        z: v[1],
        rotation_deg: Some(v[2]),
        horizon_deg: Some(v[3]),
    })
}

fn render(args: RenderArgs) -> anyhow::Result<ExitCode> {
    use sim::output::{depth_image, instance_image, rgb_image, top_down_map, write_png};
    let scene = match load_scene(&args.scene, &LoadOptions::default()) {
        Ok(scene) => std::sync::Arc::new(scene),
        Err(SimError::Scene(problems)) if args.map => return render_invalid(&args, &problems),
        Err(e) => return Err(e.into()),
    };
    let mut config = sim::EnvConfig::default();
    config.render.renderer = args.renderer;
    config.render.width = args.size;
    config.render.height = args.size;
    let mut env = sim::Env::new(config, scene.clone(), 0)?;
    if let Some(pose) = &args.pose {
        let r = env.step(&parse_pose(pose)?);
        if !r.success {
            anyhow::bail!("--pose {pose}: {}", r.error.unwrap_or_default());
        }
    }
    std::fs::create_dir_all(&args.out)
        .map_err(|e| anyhow::anyhow!("{}: {e}", args.out.display()))?;
    let frame = env
        .frame()
        .ok_or_else(|| anyhow::anyhow!("rendering is off"))?
        .clone();
    write_png(&args.out.join("rgb.png"), &rgb_image(&frame))?;
    write_png(&args.out.join("depth.png"), &depth_image(&frame, 6.0))?;
    write_png(&args.out.join("instances.png"), &instance_image(&frame))?;
    let mut written = vec!["rgb.png", "depth.png", "instances.png"];
    if args.map {
        let metadata = env.metadata();
        let grid = env.reachable_positions();
        write_png(
            &args.out.join("map.png"),
            &top_down_map(&scene, &metadata, &grid),
        )?;
        written.push("map.png");
    }
    let visible: Vec<String> = env
        .metadata()
        .objects
        .iter()
        .zip(0..)
        .filter(|(_, i)| visible_in(&frame, *i))
        .map(|(o, _)| o.id.to_string())
        .collect();
    println!("renderer: {}", env.renderer_name().unwrap_or_default());
    println!("wrote {} in {}", written.join(", "), args.out.display());
    println!("in view: {}", visible.join(", "));
    Ok(ExitCode::SUCCESS)
}

/// `render --map` of a scene that does not load: the map as authored, with the items its
/// problems name outlined in red, and the problems listed; exit status 1. Nothing else can be
/// drawn (the views need a scene that loads).
fn render_invalid(
    args: &RenderArgs,
    problems: &[sim::diagnostic::Diagnostic],
) -> anyhow::Result<ExitCode> {
    let (scene, problems) =
        match sim::load::load_scene_as_authored(&args.scene, &LoadOptions::default()) {
            Ok(drawn) => drawn,
            // Nothing resolves (a syntax error, an unknown type): no map, only the problems.
            Err(_) => {
                print_failure(
                    &args.scene,
                    &problems.iter().map(|d| d.to_string()).collect::<Vec<_>>(),
                    false,
                );
                return Ok(ExitCode::FAILURE);
            }
        };
    std::fs::create_dir_all(&args.out)
        .map_err(|e| anyhow::anyhow!("{}: {e}", args.out.display()))?;
    let map = args.out.join("map.png");
    sim::output::write_png(&map, &sim::output::authored_map(&scene, &problems))?;
    print_failure(
        &args.scene,
        &problems.iter().map(|d| d.to_string()).collect::<Vec<_>>(),
        false,
    );
    println!(
        "the scene does not load: wrote {} only (as authored, the items above outlined in red)",
        map.display()
    );
    Ok(ExitCode::FAILURE)
}

fn visible_in(frame: &sim::render::Frame, i: usize) -> bool {
    frame
        .instance
        .iter()
        .filter(|&&p| p == sim::render::InstanceId::entity(i))
        .count()
        >= 10
}

/// Parses a room type as the command line spells it.
pub fn parse_room(text: &str) -> anyhow::Result<sim::scene::RoomType> {
    use sim::scene::RoomType::*;
    Ok(match text {
        "kitchen" | "Kitchen" => Kitchen,
        "living_room" | "livingroom" | "LivingRoom" => LivingRoom,
        "bedroom" | "Bedroom" => Bedroom,
        "bathroom" | "Bathroom" => Bathroom,
        other => {
            anyhow::bail!("unknown room type {other:?} (kitchen, living_room, bedroom or bathroom)")
        }
    })
}

fn generate(args: GenerateArgs) -> anyhow::Result<ExitCode> {
    let room = parse_room(&args.room)?;
    let (text, scene) = sim::generate::generate(room, args.seed, &LoadOptions::default())?;
    sim::output::write_atomic(&args.out, text.as_bytes())?;
    println!(
        "wrote {} ({}, {} objects; passes scene check)",
        args.out.display(),
        scene.name,
        scene.entities.len()
    );
    Ok(ExitCode::SUCCESS)
}
