//! The agent crate's error type.

use thiserror::Error;

/// Everything that can go wrong in `agent`.
#[derive(Debug, Error)]
pub enum AgentError {
    /// A file could not be read or written.
    #[error("{path}: {message}")]
    Io { path: String, message: String },
    /// A data file is malformed: the file, the line (for JSON lines) and what is wrong.
    #[error("{path}{}: {message}", .line.map(|l| format!(":{l}")).unwrap_or_default())]
    Data {
        path: String,
        line: Option<usize>,
        message: String,
    },
    /// A model folder is missing a file, or a checkpoint does not match its configuration.
    #[error("model {path}: {message}")]
    Model { path: String, message: String },
    /// The chosen burn backend is unknown or not built in.
    #[error("backend {0}")]
    Backend(String),
    /// An argument out of its domain: an unknown class, a frame of the wrong size.
    #[error("{0}")]
    Invalid(String),
}

impl AgentError {
    pub(crate) fn io(path: &std::path::Path, e: impl std::fmt::Display) -> AgentError {
        AgentError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        }
    }
}
