//! The interface crate's error type.

use thiserror::Error;

/// What can go wrong reading the interface's data: an action written as text, a dataset file.
#[derive(Debug, Error)]
pub enum ApiError {
    /// An action string could not be parsed.
    #[error("bad action {text:?}: {message}")]
    ActionSyntax { text: String, message: String },
    /// A file could not be written.
    #[error("{path}: {message}")]
    Io { path: String, message: String },
    /// A dataset file could not be read, or is malformed.
    #[error("{path}: {message}")]
    Dataset { path: String, message: String },
    /// A name that is not one of the 119 mask classes.
    #[error("{0}")]
    UnknownClass(String),
}
