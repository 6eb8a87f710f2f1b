//! `cobotsense experiment lighting --images DIR --out DIR`: seed 004's lighting experiment (its Table 2)
//! without a lux meter. Each photo is taken as lit at 500 lux (the seed's "moderate artificial lighting")
//! and re-exposed at the seed's levels, 100 to 1500 lux (`core::vision::exposure`: fixed exposure, shot
//! and read noise, clipping); per level the classifier's top-1 agreement with the photo's own top-1, the
//! person detector's recall of the photo's own people (IoU >= 0.5), and the processing time.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result, bail};
use cobotsense_core::chart::{Chart, Series, Style};
use cobotsense_core::models::{ClassDetector, Detection, ImageClassifier, Task};
use cobotsense_core::rng::Rng;
use cobotsense_core::vision::exposure::{Sensor, expose};
use cobotsense_core::vision::{PackedFrame, PixelFormat};

use super::csv::CsvWriter;
use super::image_file::read_image;
use super::model_files::ModelFiles;

/// Seed 004 Table 2's levels, lux.
pub const LEVELS_LUX: [f64; 6] = [100.0, 300.0, 500.0, 700.0, 1000.0, 1500.0];
/// The light the photos are taken to have been shot in.
pub const PHOTO_LUX: f64 = 500.0;
/// Noise draws per photo and level: one draw flips a borderline photo by luck.
pub const DRAWS: usize = 5;

/// How many of `expected` one of `found` matches with IoU >= 0.5.
fn recalled(expected: &[Detection], found: &[Detection]) -> usize {
    expected
        .iter()
        .filter(|e| found.iter().any(|f| e.iou(f) >= 0.5))
        .count()
}

fn images(dir: &Path) -> Result<Vec<PathBuf>> {
    let mut paths: Vec<PathBuf> = std::fs::read_dir(dir)
        .with_context(|| format!("cannot read {}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.extension()
                .and_then(|e| e.to_str())
                .is_some_and(|e| matches!(e.to_ascii_lowercase().as_str(), "png" | "jpg" | "jpeg"))
        })
        .collect();
    paths.sort();
    if paths.is_empty() {
        bail!("{} holds no PNG or JPEG images", dir.display());
    }
    Ok(paths)
}

/// Per level: (top-1 agreements, people recalled, ms per image).
struct Level {
    agree: usize,
    recalled: usize,
    ms: Vec<f64>,
}

pub fn run(images_dir: &Path, models: Option<&Path>, out_dir: &Path, seed: u64) -> Result<(Chart, String)> {
    let files = ModelFiles::load(models, Task::Classify)?;
    let mut classifier = ImageClassifier::new(&files.card, &files.onnx, files.labels.clone())
        .with_context(|| files.context())?;
    let files = ModelFiles::load(models, Task::Detect)?;
    let mut people = ClassDetector::person(&files.card, &files.onnx, files.labels.clone())
        .with_context(|| files.context())?;
    let paths = images(images_dir)?;
    let mut levels: Vec<Level> = LEVELS_LUX
        .iter()
        .map(|_| Level {
            agree: 0,
            recalled: 0,
            ms: Vec::new(),
        })
        .collect();
    let (mut rng, sensor, mut exposed) = (Rng::new(seed), Sensor::default(), Vec::new());
    let mut total_people = 0;
    let mut per_image = CsvWriter::create(
        &out_dir.join("lighting_images.csv"),
        "image,lux,top1_id,top1_label,top1_prob,baseline_top1_id,people,baseline_people",
    )?;
    for path in &paths {
        let photo = read_image(path)?;
        let frame = photo.frame()?;
        let baseline_top = classifier.classify(&frame, 1)?;
        let baseline_people = people.detect(&frame)?;
        total_people += baseline_people.len();
        for (index, lux) in (0..LEVELS_LUX.len())
            .flat_map(|i| std::iter::repeat_n(i, DRAWS))
            .map(|i| (i, LEVELS_LUX[i]))
        {
            let level = &mut levels[index];
            expose(&photo.pixels, lux / PHOTO_LUX, &sensor, &mut rng, &mut exposed);
            let frame = PackedFrame::new(photo.width, photo.height, PixelFormat::Rgb, &exposed)?;
            let started = Instant::now();
            let top = classifier.classify(&frame, 1)?;
            let found = people.detect(&frame)?;
            level.ms.push(started.elapsed().as_secs_f64() * 1e3);
            level.agree += usize::from(top[0].id == baseline_top[0].id);
            level.recalled += recalled(&baseline_people, &found);
            per_image.row(&[
                path.file_name()
                    .map(|n| n.to_string_lossy().into_owned())
                    .unwrap_or_default(),
                lux.to_string(),
                top[0].id.to_string(),
                format!("\"{}\"", top[0].label.replace('"', "'")),
                format!("{:.4}", top[0].prob),
                baseline_top[0].id.to_string(),
                found.len().to_string(),
                baseline_people.len().to_string(),
            ])?;
        }
    }
    per_image.finish()?;
    let mut out = CsvWriter::create(
        &out_dir.join("lighting.csv"),
        "lux,images,draws,top1_agreement_pct,people,person_recall_pct,ms_per_image",
    )?;
    let n = (paths.len() * DRAWS) as f64;
    let (mut agreement, mut recall) = (Vec::new(), Vec::new());
    let mut lines = Vec::new();
    for (level, lux) in levels.iter().zip(LEVELS_LUX) {
        let agree_pct = 100.0 * level.agree as f64 / n;
        let recall_pct =
            (total_people > 0).then(|| 100.0 * level.recalled as f64 / (total_people * DRAWS) as f64);
        let ms = level.ms.iter().sum::<f64>() / level.ms.len().max(1) as f64;
        out.row(&[
            lux.to_string(),
            paths.len().to_string(),
            DRAWS.to_string(),
            format!("{agree_pct:.1}"),
            total_people.to_string(),
            recall_pct.map_or(String::new(), |r| format!("{r:.1}")),
            format!("{ms:.1}"),
        ])?;
        agreement.push((lux, agree_pct, 0.0));
        if let Some(r) = recall_pct {
            recall.push((lux, r, 0.0));
        }
        lines.push(format!(
            "{lux:.0} lux: top-1 {agree_pct:.0} %, recall {}",
            recall_pct.map_or("-".into(), |r| format!("{r:.0} %"))
        ));
    }
    out.finish()?;
    let chart = Chart {
        title: format!(
            "Seed 004 Table 2, simulated: {} photos re-exposed (photo = {PHOTO_LUX} lux)",
            paths.len()
        ),
        x_label: "illumination (lux)".into(),
        y_label: "% of the photo's own result".into(),
        series: vec![
            Series {
                name: "classifier top-1 agreement".into(),
                style: Style::Line,
                points: agreement,
            },
            Series {
                name: "person detector recall".into(),
                style: Style::Line,
                points: recall,
            },
        ],
    };
    Ok((chart, format!("lighting: {}", lines.join("; "))))
}
