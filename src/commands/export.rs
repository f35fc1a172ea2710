//! `hearth export`: Hearth's data in other tools' formats.

use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;

use anyhow::Context;
use clap::{Args, Subcommand};
use rayon::prelude::*;
use sim::splits::SceneRef;

use super::dataset_dir::{progress, splits_manifest};

#[derive(Subcommand)]
pub enum ExportCommand {
    /// ALFRED's layout files for every floor plan, as its task and navigation-graph code reads
    /// them from gen/layouts/: FloorPlan<n>-layout.npy (the reachable grid, [x, z] metres,
    /// float32), FloorPlan<n>-objects.json (the object types) and FloorPlan<n>-openable.json (a
    /// pose [x, z, rotation, horizon] that opens each openable object, by AI2-THOR-form id).
    /// Floor plans are numbered as ALFRED's (kitchens 1-30, living rooms 201-230, bedrooms
    /// 301-330, bathrooms 401-430), as traj_data.json's scene.scene_num records them.
    AlfredLayouts(AlfredLayoutsArgs),
}

#[derive(Args)]
pub struct AlfredLayoutsArgs {
    /// The folder to write into (created if missing).
    #[arg(long)]
    pub out: PathBuf,
    /// The scenes: a splits manifest, a folder with a splits.ron, or a folder of scene files.
    /// Default: the bundled scenes/splits.ron.
    #[arg(long)]
    pub scenes: Option<PathBuf>,
    /// Worker threads. Default: one per core.
    #[arg(long)]
    pub jobs: Option<usize>,
}

pub fn run(cmd: ExportCommand) -> anyhow::Result<ExitCode> {
    match cmd {
        ExportCommand::AlfredLayouts(args) => alfred_layouts(args),
    }
}

fn alfred_layouts(args: AlfredLayoutsArgs) -> anyhow::Result<ExitCode> {
    let splits = splits_manifest(args.scenes.as_deref())?;
    let plans: Vec<(SceneRef, u32)> = splits.floor_plan_numbers().into_iter().collect();
    std::fs::create_dir_all(&args.out).with_context(|| args.out.display().to_string())?;
    let (jobs, pool) = super::worker_pool(args.jobs)?;
    eprintln!(
        "export alfred-layouts: {} floor plans into {} ({jobs} jobs)",
        plans.len(),
        args.out.display()
    );
    let mut config = sim::EnvConfig::default();
    config.render.renderer = sim::render::RendererKind::Cpu;
    config.render.threads = 1;
    config.render.on_demand = true;
    let bar = progress(plans.len() as u64, "floor plans");
    let layouts: Vec<sim::output::AlfredLayout> = pool.install(|| {
        plans
            .par_iter()
            .map(|(r, num)| -> anyhow::Result<_> {
                let scene = splits
                    .load_scene(r, &sim::LoadOptions::default())
                    .with_context(|| format!("scene {}", r.name()))?;
                let layout = sim::output::alfred_layout(&config, Arc::new(scene), *num)?;
                sim::output::write_alfred_layout(&args.out, &layout)?;
                bar.inc(1);
                Ok(layout)
            })
            .collect::<anyhow::Result<_>>()
    })?;
    bar.finish_and_clear();
    let mut unopenable = 0;
    for l in &layouts {
        for id in &l.unopenable {
            eprintln!(
                "warning: FloorPlan{} ({}): no reachable pose opens {id}; left out of the openable file",
                l.num, l.scene
            );
            unopenable += 1;
        }
    }
    println!(
        "wrote {} floor plans ({} reachable positions, {} openable objects{}) to {}",
        layouts.len(),
        layouts.iter().map(|l| l.reachable.len()).sum::<usize>(),
        layouts.iter().map(|l| l.openable.len()).sum::<usize>(),
        if unopenable > 0 {
            format!(", {unopenable} that no pose opens")
        } else {
            String::new()
        },
        args.out.display()
    );
    Ok(ExitCode::SUCCESS)
}
