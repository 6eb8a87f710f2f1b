//! SSD detection (seed 002's person detector, and the 24-class OIDv4 object detector): frame -> resize ->
//! normalise -> tract -> boxes (decoded here against the SSD anchors when the graph leaves them raw) and
//! sigmoid scores -> threshold -> greedy NMS -> boxes in frame pixels.

use super::card::{BoxEncoding, DetectorOutput, ModelCard, Output, Scores, Task};
use super::labels::Labels;
use super::network::Network;
use super::output::{DEFAULT_THRESHOLD, Detection};
use super::ssd::{Anchor, Candidate, Corners, decode_box, non_max_suppression, ssd300_anchors};
use super::tensor::ModelInput;
use super::{ModelError, Timed, check_classes};
use crate::vision::ColorFrame;

/// Which score an anchor gets.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Pick {
    /// Its best class other than the background (NMS then runs across classes).
    BestClass,
    /// That class's score (a single-class detector built on a multi-class model).
    Class(usize),
}

fn sigmoid(x: f32) -> f32 {
    1.0 / (1.0 + (-x).exp())
}

/// Any SSD with a card: boxes `[1, anchors, 4]`, scores `[1, anchors, classes]`.
#[derive(Debug)]
pub struct Detector {
    card: ModelCard,
    output: DetectorOutput,
    network: Network,
    labels: Labels,
    /// Present when the boxes are raw offsets.
    anchors: Option<Vec<Anchor>>,
    input: ModelInput,
}

impl Detector {
    pub fn new(card: &ModelCard, onnx: &[u8], labels: Labels) -> Result<Self, ModelError> {
        card.expect_task(Task::Detect)?;
        let Output::Detector(output) = &card.output else {
            unreachable!("task checked above")
        };
        let network = Network::load(onnx, &card.input, &[&output.boxes, &output.scores])?;
        let (boxes, scores) = (&network.output_shapes()[0], &network.output_shapes()[1]);
        check_classes(&output.scores, scores, 3, &labels)?;
        let count = scores[1];
        if boxes.as_slice() != [1, count, 4] {
            return Err(ModelError::OutputShape {
                name: output.boxes.clone(),
                expected: format!("[1, {count}, 4]"),
                found: format!("{boxes:?}"),
            });
        }
        let anchors = match output.box_encoding {
            BoxEncoding::Corners => None,
            BoxEncoding::SsdAnchors { .. } => {
                let anchors = ssd300_anchors();
                if anchors.len() != count {
                    return Err(ModelError::OutputShape {
                        name: output.boxes.clone(),
                        expected: format!("[1, {}, 4] (the SSD 300x300 anchors)", anchors.len()),
                        found: format!("{boxes:?}"),
                    });
                }
                Some(anchors)
            }
        };
        Ok(Self {
            card: card.clone(),
            output: output.clone(),
            network,
            labels,
            anchors,
            input: ModelInput::default(),
        })
    }

    /// The model itself (e.g. to profile it).
    pub fn network(&self) -> &Network {
        &self.network
    }

    pub fn card(&self) -> &ModelCard {
        &self.card
    }

    pub fn labels(&self) -> &Labels {
        &self.labels
    }

    /// Detections in `frame` scoring above `threshold`, best first.
    pub fn detect(
        &mut self,
        frame: &impl ColorFrame,
        pick: Pick,
        threshold: f32,
    ) -> Result<Vec<Detection>, ModelError> {
        Ok(self.detect_timed(frame, pick, threshold, || 0.0)?.value)
    }

    /// [`Detector::detect`], with the model's own time on the clock `now_ms` (the frame's resize and the
    /// boxes' decoding left out, as a runtime's benchmark of the same model would).
    pub(crate) fn detect_timed(
        &mut self,
        frame: &impl ColorFrame,
        pick: Pick,
        threshold: f32,
        now_ms: impl Fn() -> f64,
    ) -> Result<Timed<Vec<Detection>>, ModelError> {
        let tensor = self.input.prepare(frame, &self.card.input);
        let Timed { value, model_ms } = self.network.run_timed(tensor, now_ms)?;
        Ok(Timed {
            value: self.detections(&value, (frame.width(), frame.height()), pick, threshold),
            model_ms,
        })
    }

    /// Detections for a prepared input tensor, boxes mapped to a frame of `size` (width, height) px.
    pub fn detect_tensor(
        &self,
        tensor: &[f32],
        size: (usize, usize),
        pick: Pick,
        threshold: f32,
    ) -> Result<Vec<Detection>, ModelError> {
        let outputs = self.network.run(tensor)?;
        Ok(self.detections(&outputs, size, pick, threshold))
    }

    /// The model's two outputs (boxes, scores) as detections in a frame of `size` px.
    fn detections(
        &self,
        outputs: &[Vec<f32>],
        size: (usize, usize),
        pick: Pick,
        threshold: f32,
    ) -> Vec<Detection> {
        let classes = self.labels.len();
        let candidates = outputs[0]
            .chunks_exact(4)
            .zip(outputs[1].chunks_exact(classes))
            .enumerate()
            .filter_map(|(i, (encoded, scores))| {
                let (class_id, score) = self.score(scores, pick, threshold)?;
                let corners = match (&self.anchors, &self.output.box_encoding) {
                    (Some(anchors), BoxEncoding::SsdAnchors { scales }) => {
                        decode_box(encoded, &anchors[i], *scales)
                    }
                    _ => Corners::from_slice(encoded),
                };
                Some(Candidate {
                    class_id,
                    score,
                    corners,
                })
            })
            .collect();
        let (width, height) = (size.0 as f32, size.1 as f32);
        non_max_suppression(candidates, threshold, self.output.nms_iou)
            .into_iter()
            .map(|c| Detection {
                label: self.labels.name(c.class_id).to_lowercase(),
                class_id: c.class_id,
                score: c.score,
                box_xyxy_px: [
                    (c.corners.xmin * width).clamp(0.0, width),
                    (c.corners.ymin * height).clamp(0.0, height),
                    (c.corners.xmax * width).clamp(0.0, width),
                    (c.corners.ymax * height).clamp(0.0, height),
                ],
            })
            .collect()
    }

    /// The anchor's class and probability when it scores above `threshold` (NMS's test, made before any
    /// box is decoded: most of the 1917 anchors score nothing).
    fn score(&self, scores: &[f32], pick: Pick, threshold: f32) -> Option<(usize, f32)> {
        let activate = |s: f32| match self.output.score_kind {
            Scores::Logits => sigmoid(s),
            Scores::Probabilities => s,
        };
        let classes = || {
            scores
                .iter()
                .enumerate()
                .filter(|(id, _)| Some(*id) != self.output.background_class)
        };
        let picked = match pick {
            Pick::Class(id) => Some((id, activate(*scores.get(id)?))),
            Pick::BestClass => {
                // The activation is monotonic: the best raw score says whether any class can pass, so
                // only those anchors activate every class (the pick stays the first of equal probabilities).
                let best_raw = classes().map(|(_, &s)| s).fold(f32::NEG_INFINITY, f32::max);
                if activate(best_raw) <= threshold {
                    return None;
                }
                classes().map(|(id, &s)| (id, activate(s))).fold(
                    None,
                    |best: Option<(usize, f32)>, (id, s)| match best {
                        Some((_, b)) if b >= s => best,
                        _ => Some((id, s)),
                    },
                )
            }
        };
        picked.filter(|&(_, s)| s > threshold)
    }

    /// The output column of the class named `name` (case-insensitive).
    pub fn class_named(&self, name: &str) -> Option<usize> {
        (0..self.labels.len()).find(|&id| self.labels.name(id).eq_ignore_ascii_case(name))
    }
}

/// A detector with the classes it reports and its score threshold: seed 002's person detector (people
/// only, score > 0.5 by default) or the 24-class OIDv4 object detector (every class but the background).
#[derive(Debug)]
pub struct ClassDetector {
    detector: Detector,
    pick: Pick,
    pub threshold: f32,
}

impl ClassDetector {
    /// People only: any detector model with a class labelled "person" (the SSDLite person model by
    /// default; the OIDv4 model works too).
    pub fn person(card: &ModelCard, onnx: &[u8], labels: Labels) -> Result<Self, ModelError> {
        let detector = Detector::new(card, onnx, labels)?;
        let person = detector
            .class_named("person")
            .ok_or_else(|| ModelError::Card("the labels have no class named \"person\"".into()))?;
        Ok(Self {
            detector,
            pick: Pick::Class(person),
            threshold: DEFAULT_THRESHOLD,
        })
    }

    /// Every class but the background (the 24-class OIDv4 SSD-MobileNetV2: person, cat, coffee cup, ...).
    pub fn objects(card: &ModelCard, onnx: &[u8], labels: Labels) -> Result<Self, ModelError> {
        Ok(Self {
            detector: Detector::new(card, onnx, labels)?,
            pick: Pick::BestClass,
            threshold: DEFAULT_THRESHOLD,
        })
    }

    pub fn detect(&mut self, frame: &impl ColorFrame) -> Result<Vec<Detection>, ModelError> {
        Ok(self.detect_timed(frame, || 0.0)?.value)
    }

    /// [`ClassDetector::detect`] with the model's own time (see [`Detector::detect_timed`]).
    pub fn detect_timed(
        &mut self,
        frame: &impl ColorFrame,
        now_ms: impl Fn() -> f64,
    ) -> Result<Timed<Vec<Detection>>, ModelError> {
        self.detector
            .detect_timed(frame, self.pick, self.threshold, now_ms)
    }

    pub fn detector(&self) -> &Detector {
        &self.detector
    }
}
