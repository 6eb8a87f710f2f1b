//! `cobotsense experiment tracking-table --y4m FILE --out DIR`: seed 002's Table 1 on a clip. The person
//! detector (the default model of the models folder) finds the people in the first frame in which it
//! finds anyone; each of them, most confident first (up to `--runs`), starts a run: a CAMShift track from
//! the person's torso (as the page starts one) over the rest of the clip, timed frame by frame.
//! Accuracy is the % of a run's frames whose track is on a reference person
//! (`core::experiments::tracking_table::on_reference`): the detector's people in that frame, or the
//! boxes of `--reference CSV`.

use std::collections::BTreeMap;
use std::path::Path;
use std::time::Instant;

use anyhow::{Context, Result, bail};
use cobotsense_core::experiments::tracking_table::on_reference;
use cobotsense_core::experiments::{Report, TrackedFrame, TrackingTable};
use cobotsense_core::models::{ClassDetector, Detection, Task};
use cobotsense_core::vision::y4m::Y4m;
use cobotsense_core::vision::{Rect, Tracker, TrackerConfig};

use super::model_files::ModelFiles;
use super::track::with_clip;

/// The columns `--reference` reads (any order; other columns are ignored, so `cobotsense track`'s own
/// CSV is a reference).
pub const REFERENCE_COLUMNS: [&str; 5] = ["frame", "box_x", "box_y", "box_w", "box_h"];

/// What the run needs.
pub struct TrackingTableInput<'a> {
    pub y4m: &'a Path,
    pub reference: Option<&'a Path>,
    pub models: Option<&'a Path>,
    pub runs: usize,
}

/// Reference boxes by frame (from 0 at the start of the clip).
#[derive(Debug, Default, PartialEq)]
pub struct References {
    by_frame: BTreeMap<usize, Vec<Rect>>,
}

impl References {
    /// Parses a reference CSV: a header naming [`REFERENCE_COLUMNS`], then one row per box (several rows
    /// of a frame: several people; a row with empty box fields, as a lost track writes: nobody).
    pub fn parse(text: &str) -> Result<Self> {
        let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty());
        let Some((_, header)) = lines.next() else {
            bail!(
                "the reference is empty: expected a header with {}",
                REFERENCE_COLUMNS.join(",")
            );
        };
        let names: Vec<&str> = header.split(',').map(str::trim).collect();
        let columns = REFERENCE_COLUMNS
            .iter()
            .map(|want| {
                names.iter().position(|n| n == want).with_context(|| {
                    format!(
                        "the reference's header has no {want:?} column (it needs {})",
                        REFERENCE_COLUMNS.join(",")
                    )
                })
            })
            .collect::<Result<Vec<usize>>>()?;
        let mut references = References::default();
        for (index, line) in lines {
            let fields: Vec<&str> = line.split(',').map(str::trim).collect();
            let field = |column: usize| fields.get(columns[column]).copied().unwrap_or("");
            let at = || format!("reference line {}", index + 1);
            let frame: usize = field(0)
                .parse()
                .with_context(|| format!("{}: frame {:?} is not a frame number", at(), field(0)))?;
            let boxes = references.by_frame.entry(frame).or_default();
            if (1..5).all(|c| field(c).is_empty()) {
                continue;
            }
            let number = |column: usize| -> Result<i32> {
                let text = field(column);
                // Whole pixels; a fractional box (another tool's) is rounded.
                let value: f64 = text.parse().with_context(|| {
                    format!("{}: {} {text:?} is not a number", at(), REFERENCE_COLUMNS[column])
                })?;
                if !value.is_finite() || value.abs() > 1e6 {
                    bail!(
                        "{}: {} {text:?} is not a pixel position",
                        at(),
                        REFERENCE_COLUMNS[column]
                    );
                }
                Ok(value.round() as i32)
            };
            let rect = Rect::new(number(1)?, number(2)?, number(3)?, number(4)?);
            if rect.is_empty() {
                bail!("{}: the box {}x{} has no area", at(), rect.width, rect.height);
            }
            boxes.push(rect);
        }
        Ok(references)
    }

    /// The last frame the reference names.
    fn last_frame(&self) -> Option<usize> {
        self.by_frame.keys().next_back().copied()
    }

    fn at(&self, frame: usize) -> &[Rect] {
        self.by_frame.get(&frame).map_or(&[], Vec::as_slice)
    }
}

/// What the run did, for the summary.
struct Started {
    frame: usize,
    people: usize,
}

pub fn run(input: &TrackingTableInput<'_>) -> Result<Report> {
    if input.runs == 0 {
        bail!("--runs must be at least 1");
    }
    let references = match input.reference {
        None => None,
        Some(path) => {
            let text =
                std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
            Some(References::parse(&text).with_context(|| format!("{}", path.display()))?)
        }
    };
    let files = ModelFiles::load(input.models, Task::Detect)?;
    let mut detector = ClassDetector::person(&files.card, &files.onnx, files.labels.clone())
        .with_context(|| files.context())?;
    with_clip(input.y4m, |clip| {
        if let Some(last) = references.as_ref().and_then(References::last_frame)
            && last >= clip.frames().len()
        {
            bail!(
                "the reference names frame {last} but {} has {} frames (frames count from 0)",
                input.y4m.display(),
                clip.frames().len()
            );
        }
        let mut detector_ms = Vec::new();
        let (table, started) = track_runs(clip, input.runs, references.as_ref(), |frame| {
            let started = Instant::now();
            let people = detector.detect(frame)?;
            detector_ms.push(started.elapsed().as_secs_f64() * 1e3);
            Ok(people)
        })?;
        let mut report = table.report();
        let against = match input.reference {
            Some(path) => format!("the boxes of {}", path.display()),
            None => "the detector's people in each frame".into(),
        };
        let detector_mean = detector_ms.iter().sum::<f64>() / detector_ms.len().max(1) as f64;
        report.summary = format!(
            "{}; runs from frame {} (the detector found {} people there; {} asked), accuracy against {against}; \
             the detector took {detector_mean:.1} ms per frame (not in the tracking time)",
            report.summary, started.frame, started.people, input.runs
        );
        Ok(report)
    })
}

/// Tracks up to `runs` people from the first frame in which `detect` finds anyone to the end of `clip`.
fn track_runs(
    clip: &Y4m<'_>,
    runs: usize,
    references: Option<&References>,
    mut detect: impl FnMut(&cobotsense_core::vision::I420Frame<'_>) -> Result<Vec<Detection>>,
) -> Result<(TrackingTable, Started)> {
    let mut table = TrackingTable::default();
    let mut trackers: Vec<Tracker> = Vec::new();
    let mut started = None;
    for (index, frame) in clip.frames().iter().enumerate() {
        let detected = match (&started, references) {
            // The reference stands in for the detector once the runs have started.
            (Some(_), Some(_)) => None,
            _ => Some(detect(frame).with_context(|| format!("frame {index}: the person detector"))?),
        };
        if started.is_none() {
            let mut people = detected.clone().unwrap_or_default();
            if people.is_empty() {
                continue;
            }
            people.sort_by(|a, b| b.score.total_cmp(&a.score));
            for person in people.iter().take(runs) {
                trackers.push(
                    Tracker::start(frame, person.torso(), TrackerConfig::default())
                        .with_context(|| format!("frame {index}: cannot start a track"))?,
                );
            }
            started = Some(Started {
                frame: index,
                people: people.len(),
            });
        }
        let detected_boxes: Vec<Rect>;
        let boxes = match references {
            Some(references) => references.at(index),
            None => {
                detected_boxes = detected.iter().flatten().map(Detection::rect).collect();
                &detected_boxes
            }
        };
        for (run, tracker) in trackers.iter_mut().enumerate() {
            let begun = Instant::now();
            let step = tracker.step(frame).with_context(|| format!("frame {index}"))?;
            let ms = begun.elapsed().as_secs_f64() * 1e3;
            let window = step.shift.window();
            table.push(
                run,
                TrackedFrame {
                    ms,
                    window,
                    on_reference: Some(on_reference(window, step.lost, boxes)),
                },
            );
        }
    }
    let Some(started) = started else {
        bail!(
            "the person detector found nobody in any of the clip's {} frames: no run to start",
            clip.frames().len()
        );
    };
    Ok((table, started))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn references_by_column_name_with_lost_rows_and_several_people() {
        let text =
            "frame,cx,box_x,box_y,box_w,box_h\n0,1,10,20,30,40\n0,1,50,60,7,8\n1,,,,,\n2,1,1.6,2,3,4\n";
        let references = References::parse(text).unwrap();
        assert_eq!(
            references.at(0),
            [Rect::new(10, 20, 30, 40), Rect::new(50, 60, 7, 8)]
        );
        assert!(references.at(1).is_empty());
        assert_eq!(references.at(2), [Rect::new(2, 2, 3, 4)]);
        assert!(references.at(9).is_empty());
        assert_eq!(references.last_frame(), Some(2));
    }

    #[test]
    fn bad_references_say_where() {
        let error = |text: &str| format!("{:#}", References::parse(text).unwrap_err());
        assert!(error("").contains("empty"));
        assert!(error("frame,box_x,box_y,box_w\n").contains("no \"box_h\" column"));
        assert!(error("frame,box_x,box_y,box_w,box_h\nx,1,2,3,4\n").contains("line 2: frame \"x\""));
        assert!(
            error("frame,box_x,box_y,box_w,box_h\n0,1,2,3,4\n1,1,2,q,4\n").contains("line 3: box_w \"q\"")
        );
        assert!(error("frame,box_x,box_y,box_w,box_h\n0,1,2,0,4\n").contains("no area"));
        assert!(error("frame,box_x,box_y,box_w,box_h\n0,1e300,2,3,4\n").contains("not a pixel position"));
    }
}
