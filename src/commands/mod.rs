//! One module per subcommand.

pub mod bench;
pub mod dagger;
pub mod dataset;
pub mod dataset_dir;
pub mod eval;
pub mod export;
pub mod features;
pub mod generate;
pub mod lang;
pub mod perception;
pub mod play;
pub mod replay;
pub mod report;
pub mod run;
pub mod scene;
pub mod train;

use std::path::{Path, PathBuf};

/// Scene files named by `paths`: files as given (split manifests left out), folders searched
/// (not recursively) for `*.ron` files that hold a scene, sorted by name.
pub fn scene_files(paths: &[PathBuf]) -> anyhow::Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    for p in paths {
        if p.is_dir() {
            out.extend(sim::splits::scene_files_in(p)?);
        } else if !is_manifest_file(p) {
            // A missing file is kept, for loading to report it.
            out.push(p.clone());
        }
    }
    Ok(out)
}

/// Whether `path` is a split manifest (its top-level item is `Splits(`), not a scene.
pub fn is_manifest_file(path: &Path) -> bool {
    path.is_file() && !sim::splits::is_scene_file(path)
}

/// Reads an environment configuration (RON, or JSON for `.json` files); the defaults otherwise.
/// Unknown fields are refused, naming the file and position.
pub fn env_config(path: Option<&Path>) -> anyhow::Result<sim::EnvConfig> {
    let Some(path) = path else {
        return Ok(sim::EnvConfig::default());
    };
    let text =
        std::fs::read_to_string(path).map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
    let config: sim::EnvConfig = if path.extension().is_some_and(|e| e == "json") {
        serde_json::from_str(&text)
            .map_err(|e| anyhow::anyhow!("{}:{}:{}: {e}", path.display(), e.line(), e.column()))?
    } else {
        ron::from_str(&text)
            .map_err(|e| anyhow::anyhow!("{}:{}: {}", path.display(), e.span.start, e.code))?
    };
    config
        .agent
        .validate()
        .map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
    config
        .render
        .validate()
        .map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
    Ok(config)
}

/// Stack of worker threads: loading a scene (parsing, validating, building its physics world)
/// needs more than the 2 MiB a spawned thread gets by default; the main thread has 8 MiB.
pub const WORKER_STACK_BYTES: usize = 16 << 20;

/// The worker pool of `gen` and `eval`: `jobs` threads (default one per core), with stacks of
/// [`WORKER_STACK_BYTES`]. Returns the thread count and the pool.
pub fn worker_pool(jobs: Option<usize>) -> anyhow::Result<(usize, rayon::ThreadPool)> {
    let jobs = jobs.unwrap_or_else(cores).max(1);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .stack_size(WORKER_STACK_BYTES)
        .build()?;
    Ok((jobs, pool))
}

/// The threads one worker's own operations (the visual encoder's convolutions) may spread over
/// when `jobs` workers (default: one per core) share the cores: the cores left to each, at least
/// one, so workers do not contend for each other's cores.
pub fn inner_threads(jobs: Option<usize>) -> usize {
    (cores() / jobs.unwrap_or_else(cores).max(1)).max(1)
}

/// The machine's cores (1 when unknown): the default number of workers.
fn cores() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// How `gen` and `eval` set up the environment of each episode.
#[derive(clap::Args, Clone, Debug)]
pub struct EpisodeArgs {
    /// The scenes the dataset is made from: a splits manifest, a folder with a splits.ron, or a
    /// folder of scene files (one split, `all`). Default: the bundled scenes/splits.ron.
    #[arg(long)]
    pub scenes: Option<std::path::PathBuf>,
    /// Renderer backend: auto, gpu or cpu.
    #[arg(long, default_value = "cpu")]
    pub renderer: sim::render::RendererKind,
    /// Environment configuration (agent, physics, render), RON or JSON.
    #[arg(long)]
    pub config: Option<std::path::PathBuf>,
}

impl Default for EpisodeArgs {
    fn default() -> Self {
        EpisodeArgs {
            scenes: None,
            renderer: sim::render::RendererKind::Cpu,
            config: None,
        }
    }
}

impl EpisodeArgs {
    /// The configuration each parallel episode runs with (see [`episode_worker_config`]).
    pub fn worker_config(&self) -> anyhow::Result<sim::EnvConfig> {
        Ok(episode_worker_config(
            env_config(self.config.as_deref())?,
            self.renderer,
        ))
    }
}

/// `config` set up for one of many episodes running in parallel (generation, evaluation): each renders with `renderer` on its own thread, and only when a frame is needed;
/// episodes start where their data says, not at a random pose.
pub fn episode_worker_config(
    mut config: sim::EnvConfig,
    renderer: sim::render::RendererKind,
) -> sim::EnvConfig {
    config.render.renderer = renderer;
    config.render.threads = 1;
    config.render.on_demand = true;
    config.random_start = false;
    config
}
