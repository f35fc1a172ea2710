//! A model folder: its files, written atomically, read with errors naming them.

use std::path::{Path, PathBuf};

use serde::Deserialize;

use super::config::TrainConfig;
use crate::classifier::ClassifierConfig;
use crate::encoder::LanguageEncoderConfig;
use crate::error::AgentError;

/// The files of a model folder.
pub(crate) fn files(dir: &Path) -> (PathBuf, PathBuf, PathBuf, PathBuf, PathBuf) {
    (
        dir.join("config.json"),
        dir.join("vocab.json"),
        dir.join("classes.json"),
        dir.join("model.bpk"),
        dir.join("progress.json"),
    )
}

pub(crate) fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), AgentError> {
    hearth_api::write_atomic(path, bytes).map_err(|e| match e {
        hearth_api::ApiError::Io { path, message } => AgentError::Io { path, message },
        other => AgentError::io(path, other),
    })
}

pub(crate) fn read_json<T: for<'de> Deserialize<'de>>(
    path: &Path,
    dir: &Path,
) -> Result<T, AgentError> {
    let text = std::fs::read_to_string(path).map_err(|e| AgentError::Model {
        path: dir.display().to_string(),
        message: format!("{}: {e}", path.display()),
    })?;
    serde_json::from_str(&text).map_err(|e| AgentError::Model {
        path: dir.display().to_string(),
        message: format!("{}:{}: {e}", path.display(), e.line()),
    })
}

pub(crate) fn classifier_config(
    config: &TrainConfig,
    vocab: usize,
    classes: usize,
) -> ClassifierConfig {
    ClassifierConfig::new(
        LanguageEncoderConfig::new(vocab)
            .with_embed_dim(config.embed_dim)
            .with_hidden(config.hidden),
        classes,
    )
}
