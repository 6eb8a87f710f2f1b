//! `cobotsense classify IMAGE...`: the top ImageNet classes of each image (seed 004's labels), as a
//! table or JSON Lines (`{"image":..,"top":[{"id":..,"label":..,"prob":..},..]}`).

use std::io::Write;
use std::time::Instant;

use anyhow::{Context, Result};
use cobotsense_core::models::{ImageClassifier, Prediction, Task};
use serde::Serialize;

use super::image_file::read_image;
use super::model_args::ClassifyArgs;
use super::model_files::ModelFiles;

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
