//! `hearth`: the household simulator's command line.

mod commands;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Hearth: a household simulator and embodied-AI benchmark (AI2-THOR semantics, ALFRED tasks), headless.
#[derive(Parser)]
#[command(name = "hearth", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// The main job: check the bundled scenes, generate an unseen split, evaluate the expert, write a GIF.
    Run(commands::run::RunArgs),
    /// Work with scene files.
    #[command(subcommand)]
    Scene(commands::scene::SceneCommand),
    /// Step through a scene with a list of actions, printing each step's result.
    Play(commands::play::PlayArgs),
    /// Time navigation steps with physics and rendering; prints one JSON object.
    Bench(commands::bench::BenchArgs),
    /// Generate expert demonstrations of a split as an ALFRED-style dataset.
    Gen(commands::generate::GenArgs),
    /// Run an agent closed-loop on a dataset split and score it (SR, GC, PLWSR, PLWGC).
    Eval(commands::eval::EvalArgs),
    /// Questions about a generated dataset as a whole (coverage of ALFRED's task distribution).
    #[command(subcommand)]
    Dataset(commands::dataset::DatasetCommand),
    /// Re-execute an episode from its traj_data.json and verify its final state and goal.
    Replay(commands::replay::ReplayArgs),
    /// Train and evaluate MCR-Agent's language modules (PCC, OEM) on ALFRED's instructions.
    #[command(subcommand)]
    Lang(commands::lang::LangCommand),
    /// Train, score and look at the agent's perception: the visual encoder and the mask model.
    #[command(subcommand)]
    Perception(commands::perception::PerceptionCommand),
    /// Train MCR-Agent's policies by imitation on a dataset's demonstrations.
    #[command(subcommand)]
    Train(commands::train::TrainCommand),
    /// Hearth's data in other tools' formats (ALFRED's layout files).
    #[command(subcommand)]
    Export(commands::export::ExportCommand),
    /// Collect finished evaluations into tables (the ablation table over seeds).
    #[command(subcommand)]
    Report(commands::report::ReportCommand),
}

fn main() -> ExitCode {
    // Mesa's Vulkan and EGL drivers probe for a Wayland display and complain on stderr when
    // XDG_RUNTIME_DIR is unset, as on headless machines; Hearth renders off-screen and needs no
    // display, so point it at the temporary folder. This runs before any thread exists.
    if std::env::var_os("XDG_RUNTIME_DIR").is_none() {
        // SAFETY: single-threaded here; nothing else reads or writes the environment yet.
        unsafe { std::env::set_var("XDG_RUNTIME_DIR", std::env::temp_dir()) };
    }
    // Output piped into `head` and the like ends when the reader stops reading: die of SIGPIPE
    // quietly, as Unix tools do, instead of panicking on the next print.
    #[cfg(unix)]
    // SAFETY: restores the default disposition of one signal before any thread exists.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    // Evaluation and inference allocate feature maps of megabytes per frame: keep freed memory
    // for reuse rather than faulting it in again (as training always has).
    agent::keep_freed_memory();
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run(args) => commands::run::run(args),
        Command::Scene(cmd) => commands::scene::run(cmd),
        Command::Play(args) => commands::play::run(args),
        Command::Bench(args) => commands::bench::run(args),
        Command::Gen(args) => commands::generate::run(args),
        Command::Eval(args) => commands::eval::run(args),
        Command::Dataset(cmd) => commands::dataset::run(cmd),
        Command::Replay(args) => commands::replay::run(args),
        Command::Lang(cmd) => commands::lang::run(cmd),
        Command::Perception(cmd) => commands::perception::run(cmd),
        Command::Train(cmd) => commands::train::run(cmd),
        Command::Report(cmd) => commands::report::run(cmd),
        Command::Export(cmd) => commands::export::run(cmd),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(2)
        }
    }
}
