//! `hearth perception features`: the frozen encoder's features of every step's five views,
//! cached beside each episode as `features.npy` for training the policies.

use std::collections::HashMap;
use std::path::Path;
use std::process::ExitCode;
use std::sync::Arc;
use std::time::Instant;

use agent::perception::FeatureEncoder;
use anyhow::Context;
use hearth_api::npy::write_npy_f16;
use rayon::prelude::*;
use sim::dataset::{DatasetDir, TrajData};
use sim::output::write_atomic;
use sim::{Env, Scene};

use super::dataset_dir::{load_dataset_scenes, progress};
use super::perception::FeaturesArgs;

/// The file each episode's features go to.
pub const FEATURES_NPY: &str = "features.npy";

pub fn run(a: FeaturesArgs) -> anyhow::Result<ExitCode> {
    let (jobs, pool) = super::worker_pool(a.jobs)?;
    let encoder = Arc::new(
        FeatureEncoder::load(&super::eval::model_dir(&a.model, "encoder"))?
            .with_threads(super::inner_threads(Some(jobs))),
    );
    let mut paths = DatasetDir::new(&a.data).episodes(&a.split)?;
    anyhow::ensure!(
        !paths.is_empty(),
        "{}: no episodes of split {:?} (run `hearth gen --split {} --out {}` first)",
        a.data.display(),
        a.split,
        a.split,
        a.data.display()
    );
    if let Some(n) = a.limit {
        paths.truncate(n);
    }
    let todo: Vec<_> = paths
        .iter()
        .filter(|p| !p.with_file_name(FEATURES_NPY).exists())
        .cloned()
        .collect();
    let trajs: Vec<TrajData> = pool.install(|| {
        todo.par_iter()
            .map(|p| TrajData::load(p))
            .collect::<Result<_, _>>()
    })?;
    let mut refs: Vec<_> = trajs.iter().map(|t| t.scene.hearth_scene.clone()).collect();
    refs.sort();
    refs.dedup();
    let scenes: HashMap<_, Arc<Scene>> = pool
        .install(|| load_dataset_scenes(Some(&a.data), &a.split, a.env.scenes.as_deref(), &refs))?
        .into_iter()
        .collect();
    let mut config = a.env.worker_config()?;
    config.render.colour = true;
    let (channels, cells) = encoder.shape();
    eprintln!(
        "features of {} episodes of {} ({} already done; {jobs} jobs): {} bytes per step (5 views x {channels} x {cells} x {cells} f16)",
        todo.len(),
        a.split,
        paths.len() - todo.len(),
        5 * channels * cells * cells * 2
    );
    let bar = progress(todo.len() as u64, "episodes");
    let started = Instant::now();
    let steps: Vec<usize> = pool.install(|| {
        todo.par_iter()
            .zip(&trajs)
            .map(|(path, traj)| {
                let scene = scenes[&traj.scene.hearth_scene].clone();
                let n = episode_features(path, traj, scene, &config, &encoder)
                    .with_context(|| path.display().to_string())?;
                bar.inc(1);
                Ok(n)
            })
            .collect::<anyhow::Result<_>>()
    })?;
    bar.finish_and_clear();
    let seconds = started.elapsed().as_secs_f64();
    let total: usize = steps.iter().sum();
    println!(
        "{} episodes, {total} steps in {seconds:.1} s ({:.1} steps/s); {:.1} MB written",
        todo.len(),
        total as f64 / seconds.max(1e-9),
        (total * 5 * channels * cells * cells * 2) as f64 / 1e6
    );
    Ok(ExitCode::SUCCESS)
}

/// Replays one episode, encoding the five views before each action and after the last, and
/// writes its `features.npy`; returns the steps written.
fn episode_features(
    traj_path: &Path,
    traj: &TrajData,
    scene: Arc<Scene>,
    config: &sim::EnvConfig,
    encoder: &FeatureEncoder,
) -> anyhow::Result<usize> {
    let demo = traj.demonstration()?;
    let mut env = Env::new(config.clone(), scene.clone(), 0)?;
    env.start_episode(scene, traj)?;
    let mut features = Vec::new();
    for k in 0..=demo.actions.len() {
        features.extend(step_features(&mut env, encoder)?);
        if let Some(a) = demo.actions.get(k) {
            let r = env.step(&a.action);
            anyhow::ensure!(
                r.success,
                "replay diverged at action {k} ({}): {}",
                a.action.name(),
                r.error.unwrap_or_default()
            );
        }
    }
    let (channels, cells) = encoder.shape();
    let steps = demo.actions.len() + 1;
    let bytes = write_npy_f16(&[steps, 5, channels, cells, cells], &features);
    write_atomic(&traj_path.with_file_name(FEATURES_NPY), &bytes)?;
    Ok(steps)
}

/// The encoder's features of the five views in MCR-Agent's order: left, up, front, down, right.
fn step_features(env: &mut Env, encoder: &FeatureEncoder) -> anyhow::Result<Vec<f32>> {
    let front = env.frame().cloned().context("features need rendering")?;
    let around = env.surround_views();
    let around: Vec<_> = around.iter().map(|f| f.rgb_view()).collect();
    let views = agent::mcr::panorama(front.rgb_view(), &around)
        .context("features need the four surround views")?;
    Ok(encoder.encode(&views)?)
}
