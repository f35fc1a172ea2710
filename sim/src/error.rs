//! The simulator's error type.

use thiserror::Error;

use crate::diagnostic::Diagnostic;

/// Everything that can go wrong in `sim`. A refused *action* is not an error: it is a
/// [`StepResult`](crate::StepResult) with `success: false` and a message, as in AI2-THOR.
#[derive(Debug, Error)]
pub enum SimError {
    /// A file could not be read or written.
    #[error("{path}: {message}")]
    Io { path: String, message: String },
    /// The catalogue file is malformed.
    #[error("catalogue {origin}: {message}")]
    Catalogue { origin: String, message: String },
    /// A scene failed to load or validate; every problem found is listed.
    #[error("{}", format_diagnostics(.0))]
    Scene(Vec<Diagnostic>),
    /// The agent cannot stand at the pose it was to be placed at (the reason).
    #[error("{0}")]
    Placement(String),
    /// A configuration value is out of range.
    #[error("config: {0}")]
    Config(String),
    /// An image, an animation or a scene file could not be encoded.
    #[error("encode: {0}")]
    Encode(String),
    /// A URDF model is malformed or outside Hearth's limits (the reason).
    #[error("{0}")]
    Urdf(String),
    /// The renderer could not start or draw.
    #[error("render: {0}")]
    Render(String),
    /// The expert could not carry out a task (the task is then not emitted).
    #[error("expert: {0}")]
    Expert(String),
    /// A dataset file is malformed or does not match the simulator.
    #[error("{path}: {message}")]
    Dataset { path: String, message: String },
    /// An action string or a dataset file of the interface crate could not be read.
    #[error(transparent)]
    Api(#[from] hearth_api::ApiError),
}

fn format_diagnostics(list: &[Diagnostic]) -> String {
    list.iter()
        .map(|d| d.to_string())
        .collect::<Vec<_>>()
        .join("\n")
}
