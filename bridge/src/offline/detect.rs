//! `cobotsense detect IMAGE...`: people (the default SSDLite person model, seed 002) or objects (the
//! OIDv4 SSD with `--model .../ssd_mbv2_oidv4.json`) in each image, boxes in image pixels, as a table or
//! JSON Lines (`{"image":..,"detections":[{"label":..,"score":..,"box_xyxy_px":[x1,y1,x2,y2]},..]}`).

use std::io::Write;
use std::time::Instant;

use anyhow::{Context, Result, bail};
use cobotsense_core::models::{Detector, Pick, Task};
use serde::Serialize;

use super::image_file::read_image;
use super::model_args::DetectArgs;
use super::model_files::ModelFiles;

/// One JSON line, fields in this order.
#[derive(Serialize)]
struct Line<'a> {
    image: String,
    detections: Vec<Found<'a>>,
}

#[derive(Serialize)]
struct Found<'a> {
    label: &'a str,
    score: f32,
    box_xyxy_px: [f32; 4],
}

pub fn run(args: &DetectArgs) -> Result<()> {
    if !(0.0..=1.0).contains(&args.threshold) {
        bail!("--threshold {} is not in 0..1", args.threshold);
    }
    let files = ModelFiles::load(args.model.as_deref(), Task::Detect)?;
    let mut detector =
        Detector::new(&files.card, &files.onnx, files.labels.clone()).with_context(|| files.context())?;
    let pick = match &args.class {
        None => Pick::BestClass,
        Some(name) => Pick::Class(
            detector
                .class_named(name)
                .with_context(|| format!("{} has no class {name:?}", files.context()))?,
        ),
    };
    let mut out = std::io::stdout().lock();
    for path in &args.images {
        let photo = read_image(path)?;
        let frame = photo.frame().with_context(|| format!("{}", path.display()))?;
        let started = Instant::now();
        let found = detector.detect(&frame, pick, args.threshold)?;
        let ms = started.elapsed().as_secs_f64() * 1e3;
        if args.json {
            let line = Line {
                image: path.display().to_string(),
                detections: found
                    .iter()
                    .map(|d| Found {
                        label: &d.label,
                        score: d.score,
                        box_xyxy_px: d.box_xyxy_px,
                    })
                    .collect(),
            };
            writeln!(out, "{}", serde_json::to_string(&line)?)?;
        } else {
            writeln!(out, "{} ({ms:.0} ms): {} found", path.display(), found.len())?;
            for d in &found {
                let [x1, y1, x2, y2] = d.box_xyxy_px;
                writeln!(
                    out,
                    "  {:5.3}  {:12}  {x1:.0},{y1:.0} - {x2:.0},{y2:.0}",
                    d.score, d.label
                )?;
            }
        }
    }
    Ok(())
}
