//! A training run's folder: the configuration, the weights, the optimizer and the progress
//! report, saved after every epoch (progress last: it marks the epoch done) and resumed from
//! the last finished one. Shared by every trainer of the crate.

use std::path::{Path, PathBuf};

use burn::module::Module;
use burn::optim::ModuleOptimizer;
use serde::Serialize;
use serde::de::DeserializeOwned;

use super::model_dir::write_atomic;
use crate::error::AgentError;

/// The files of a run folder.
pub struct RunFiles {
    pub config: PathBuf,
    pub model: PathBuf,
    pub optimizer: PathBuf,
    pub progress: PathBuf,
}

impl RunFiles {
    pub fn of(dir: &Path) -> RunFiles {
        RunFiles {
            config: dir.join("config.json"),
            model: dir.join("model.bpk"),
            optimizer: dir.join("optimizer.bpk"),
            progress: dir.join("progress.json"),
        }
    }
}

fn model_error(out: &Path, path: &Path, e: impl std::fmt::Display) -> AgentError {
    AgentError::Model {
        path: out.display().to_string(),
        message: format!("{}: {e}", path.display()),
    }
}

/// Resumes the run `out` holds: `None` when it holds none; its report, with the weights and
/// optimizer loaded, when `same_run` accepts its saved configuration (JSON); an error when it
/// was made with another configuration.
pub(crate) fn resume<M: Module, R: DeserializeOwned>(
    model: &mut M,
    optim: &mut ModuleOptimizer,
    same_run: &dyn Fn(&str) -> bool,
    out: &Path,
) -> Result<Option<R>, AgentError> {
    let files = RunFiles::of(out);
    if !files.progress.exists() {
        return Ok(None);
    }
    let saved = std::fs::read_to_string(&files.config)
        .map_err(|e| model_error(out, &files.config, e))?;
    if !same_run(&saved) {
        return Err(AgentError::Model {
            path: out.display().to_string(),
            message: "holds a run with another configuration; use a new folder".into(),
        });
    }
    let text = std::fs::read_to_string(&files.progress)
        .map_err(|e| model_error(out, &files.progress, e))?;
    let report: R = serde_json::from_str(&text).map_err(|e| {
        model_error(out, &files.progress, format!("line {}: {e}", e.line()))
    })?;
    *model = model
        .clone()
        .try_load_file(&files.model)
        .map_err(|e| model_error(out, &files.model, format!("{e:?}")))?;
    *optim = optim
        .clone()
        .load(&files.optimizer)
        .map_err(|e| model_error(out, &files.optimizer, format!("{e:?}")))?;
    Ok(Some(report))
}

/// Saves an epoch: weights and optimizer first, progress last.
pub(crate) fn checkpoint<M: Module, R: Serialize>(
    model: &M,
    optim: &ModuleOptimizer,
    report: &R,
    out: &Path,
) -> Result<(), AgentError> {
    let files = RunFiles::of(out);
    let saving = |e: String| AgentError::Model {
        path: out.display().to_string(),
        message: format!("saving: {e}"),
    };
    let tmp = files.model.with_extension("bpk.tmp");
    model
        .valid()
        .save_file(&tmp)
        .map_err(|e| saving(format!("{e:?}")))?;
    std::fs::rename(&tmp, &files.model).map_err(|e| AgentError::io(&files.model, e))?;
    let otmp = files.optimizer.with_extension("bpk.tmp");
    optim.save(&otmp).map_err(|e| saving(format!("{e:?}")))?;
    std::fs::rename(&otmp, &files.optimizer).map_err(|e| AgentError::io(&files.optimizer, e))?;
    write_atomic(
        &files.progress,
        serde_json::to_string_pretty(report)
            .expect("report serialises")
            .as_bytes(),
    )
}

/// Loads `dir`'s weights (`model.bpk`, f32 or f16) into `module`.
pub(crate) fn load_weights<M: Module>(module: M, dir: &Path) -> Result<M, AgentError> {
    let path = RunFiles::of(dir).model;
    let error = |e: burn::store::RecordError| AgentError::Model {
        path: dir.display().to_string(),
        message: format!("{}: {e:?}", path.display()),
    };
    let record = burn::store::ModuleRecord::load(&path).map_err(error)?;
    module
        .try_load_record(record.cast_to_module_dtype())
        .map_err(error)
}
