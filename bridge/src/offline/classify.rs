//! `cobotsense classify IMAGE...`: the top ImageNet classes of each image (seed 004's labels), as a
//! table or JSON Lines (`{"image":..,"top":[{"id":..,"label":..,"prob":..},..]}`).

use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Context, Result};
use clap::Args;
use cobotsense_core::models::{ImageClassifier, Prediction, Task};
use serde::Serialize;

use super::model_files::{ModelFiles, read_image};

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

/// One JSON line, fields in this order.
#[derive(Serialize)]
struct Line<'a> {
    image: String,
    top: &'a [Prediction],
}

pub fn run(args: &ClassifyArgs) -> Result<()> {
    let files = ModelFiles::load(args.model.as_deref(), Task::Classify)?;
    let mut classifier = ImageClassifier::new(&files.card, &files.onnx, files.labels.clone())
        .with_context(|| files.context())?;
    let mut out = std::io::stdout().lock();
    for path in &args.images {
        let photo = read_image(path)?;
        let frame = photo.frame().with_context(|| format!("{}", path.display()))?;
        let started = Instant::now();
        let top = classifier.classify(&frame, args.top)?;
        let ms = started.elapsed().as_secs_f64() * 1e3;
        if args.json {
            let line = Line {
                image: path.display().to_string(),
                top: &top,
            };
            writeln!(out, "{}", serde_json::to_string(&line)?)?;
        } else {
            writeln!(out, "{} ({ms:.0} ms)", path.display())?;
            for p in &top {
                writeln!(out, "  {:6.2} %  {:4}  {}", p.prob * 100.0, p.id, p.label)?;
            }
        }
    }
    Ok(())
}
