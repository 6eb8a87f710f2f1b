//! The arguments of the offline tools that run the image models (`classify`, `detect`): here, apart
//! from the code that runs the models, so that every build has the same command line, also one
//! without the `models` feature (`crate::build_features`).

use std::path::PathBuf;

use clap::Args;

/// `cobotsense classify`.
#[derive(Debug, Args)]
pub struct ClassifyArgs {
    /// PNG or JPEG images.
    #[arg(required = true, value_name = "IMAGE")]
    pub images: Vec<PathBuf>,
    /// A models folder, a model card (.json) or an ONNX file with its card beside it
    /// [default: $COBOTSENSE_MODELS, public/models or dist/models, EfficientNet-Lite0].
    #[arg(long, value_name = "DIR_OR_FILE")]
    pub model: Option<PathBuf>,
    /// How many classes to report per image.
    #[arg(long, default_value_t = 3)]
    pub top: usize,
    /// One JSON object per image per line instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// `cobotsense detect`.
#[derive(Debug, Args)]
pub struct DetectArgs {
    /// PNG or JPEG images.
    #[arg(required = true, value_name = "IMAGE")]
    pub images: Vec<PathBuf>,
    /// A models folder, a model card (.json) or an ONNX file with its card beside it
    /// [default: $COBOTSENSE_MODELS, public/models or dist/models, the SSDLite person detector].
    #[arg(long, value_name = "DIR_OR_FILE")]
    pub model: Option<PathBuf>,
    /// Report detections scoring above this (0..1).
    #[arg(long, default_value_t = 0.5)]
    pub threshold: f32,
    /// Only this class (e.g. `person` with the OIDv4 model: that class's own score per box).
    #[arg(long, value_name = "LABEL")]
    pub class: Option<String>,
    /// One JSON object per image per line instead of a table.
    #[arg(long)]
    pub json: bool,
}
