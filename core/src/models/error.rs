//! Why a model cannot be loaded or run: a bad model card, an ONNX file that does not match its card, a
//! labels file of the wrong length, a frame that cannot be read. Each names what is wrong.

use crate::vision::VisionError;

#[derive(Debug, thiserror::Error)]
pub enum ModelError {
    #[error("model card is not valid: {0}")]
    Card(String),
    #[error("model card is for a {found} model, expected a {expected} model")]
    WrongTask {
        expected: &'static str,
        found: &'static str,
    },
    #[error("ONNX model could not be loaded: {0}")]
    Onnx(String),
    #[error("the model has no input named {name:?} (its inputs: {found})")]
    NoSuchInput { name: String, found: String },
    #[error("the model has no output named {name:?} (its outputs: {found})")]
    NoSuchOutput { name: String, found: String },
    #[error("the model's input {name:?} has shape {found}, the card says {expected}")]
    InputShape {
        name: String,
        expected: String,
        found: String,
    },
    #[error("the model's output {name:?} has shape {found}, expected {expected}")]
    OutputShape {
        name: String,
        expected: String,
        found: String,
    },
    #[error("the labels have {labels} classes but the model outputs {outputs}")]
    LabelCount { labels: usize, outputs: usize },
    #[error("inference failed: {0}")]
    Run(String),
    #[error(transparent)]
    Frame(#[from] VisionError),
}

#[cfg(feature = "models")]
impl ModelError {
    pub(crate) fn onnx(error: impl std::fmt::Display) -> Self {
        Self::Onnx(format!("{error:#}"))
    }

    pub(crate) fn run(error: impl std::fmt::Display) -> Self {
        Self::Run(format!("{error:#}"))
    }
}
