//! The worker's models and what it does with a frame: holds one loaded model per role and runs the
//! roles a frame message asks for, each with its own time. Pure (no browser APIs), tested natively.

use cobotsense_core::models::{
    ClassDetector, ImageClassifier, Labels, ModelCard, ModelError, output::DEFAULT_TOP,
};
use cobotsense_core::models::{Profile, Timed};
use cobotsense_core::vision::{ColorFrame, VisionError};
use cobotsense_core::worker_protocol::{FrameLayout, FromWorker, Outcome, Role, RoleResult};

/// How many of a model's slowest nodes a profile names.
const SLOWEST_NODES: usize = 12;

/// A loaded model for one role.
#[derive(Debug)]
enum Loaded {
    /// The person detector (the detector's "person" class; any detector with one works) or the object
    /// detector (every class).
    Detect(ClassDetector),
    Classify(ImageClassifier),
}

/// The worker's models, at most one per role.
#[derive(Debug, Default)]
pub struct Engine {
    models: Vec<(Role, Loaded)>,
}

impl Engine {
    /// Builds and keeps the model for `role` (replacing an earlier one); returns its name.
    pub fn load(
        &mut self,
        role: Role,
        card: &ModelCard,
        onnx: &[u8],
        labels: Labels,
    ) -> Result<String, ModelError> {
        let loaded = match role {
            Role::Person => Loaded::Detect(ClassDetector::person(card, onnx, labels)?),
            Role::Classify => Loaded::Classify(ImageClassifier::new(card, onnx, labels)?),
            Role::Objects => Loaded::Detect(ClassDetector::objects(card, onnx, labels)?),
        };
        self.models.retain(|(r, _)| *r != role);
        self.models.push((role, loaded));
        Ok(card.name.clone())
    }

    /// Runs `roles` on a frame of `size` whose `pixels` are laid out as `layout`; `now_ms` is the clock
    /// the times are taken with. A buffer that does not hold such a frame fails every role, saying why.
    pub fn run(
        &mut self,
        id: u64,
        (width, height): (usize, usize),
        (layout, pixels): (FrameLayout, &[u8]),
        roles: &[Role],
        threshold: f32,
        now_ms: impl Fn() -> f64,
    ) -> FromWorker {
        let outcomes = layout
            .frame(width, height, pixels)
            .map(|frame| self.run_roles(&frame, roles, threshold, now_ms));
        FromWorker::Result {
            id,
            outcomes: outcomes.unwrap_or_else(|error: VisionError| {
                let message = error.to_string();
                roles
                    .iter()
                    .map(|&role| RoleResult {
                        role,
                        outcome: Outcome::Failed {
                            message: message.clone(),
                        },
                        ms: 0.0,
                        model_ms: 0.0,
                    })
                    .collect()
            }),
        }
    }

    /// Where the time of `role`'s model goes: `runs` runs (after a warm-up) of an all-zero input tensor,
    /// node by node on the clock `now_ms`, per operator kind and the slowest nodes, slowest first (the
    /// times do not depend on the values).
    pub fn profile(&self, role: Role, runs: usize, now_ms: impl Fn() -> f64) -> Result<Profile, String> {
        let Some((_, model)) = self.models.iter().find(|(r, _)| *r == role) else {
            return Err(format!("no {} model is loaded", role.name()));
        };
        let (network, input) = match model {
            Loaded::Detect(detector) => (detector.detector().network(), &detector.detector().card().input),
            Loaded::Classify(classifier) => (classifier.network(), &classifier.card().input),
        };
        let tensor = vec![0.0f32; input.shape().iter().product()];
        network
            .profile(&tensor, runs, SLOWEST_NODES, now_ms)
            .map_err(|error| error.to_string())
    }

    fn run_roles(
        &mut self,
        frame: &impl ColorFrame,
        roles: &[Role],
        threshold: f32,
        now_ms: impl Fn() -> f64,
    ) -> Vec<RoleResult> {
        let mut outcomes = Vec::with_capacity(roles.len());
        for &role in roles {
            let started = now_ms();
            let (outcome, model_ms) = match self.models.iter_mut().find(|(r, _)| *r == role) {
                None => (
                    Outcome::Failed {
                        message: format!("no {} model is loaded", role.name()),
                    },
                    0.0,
                ),
                Some((_, model)) => match run_one(model, frame, threshold, &now_ms) {
                    Ok(Timed { value, model_ms }) => (value, model_ms),
                    Err(error) => (
                        Outcome::Failed {
                            message: error.to_string(),
                        },
                        0.0,
                    ),
                },
            };
            outcomes.push(RoleResult {
                role,
                outcome,
                ms: now_ms() - started,
                model_ms,
            });
        }
        outcomes
    }
}

fn run_one(
    model: &mut Loaded,
    frame: &impl ColorFrame,
    threshold: f32,
    now_ms: &impl Fn() -> f64,
) -> Result<Timed<Outcome>, ModelError> {
    Ok(match model {
        Loaded::Detect(detector) => {
            detector.threshold = threshold;
            let timed = detector.detect_timed(frame, now_ms)?;
            Timed {
                value: Outcome::Detections {
                    detections: timed.value,
                },
                model_ms: timed.model_ms,
            }
        }
        Loaded::Classify(classifier) => {
            let timed = classifier.classify_timed(frame, DEFAULT_TOP, now_ms)?;
            Timed {
                value: Outcome::Labels { labels: timed.value },
                model_ms: timed.model_ms,
            }
        }
    })
}

#[cfg(all(test, not(target_arch = "wasm32")))]
#[allow(
    clippy::unwrap_used,
    reason = "tests: a panic is a failed test with its message"
)]
mod tests {
    use super::*;
    use std::path::Path;

    /// BT.601 limited-range RGB -> I420 (chroma from each 2x2 block's mean), as a camera would send it.
    fn i420_from_rgba(rgba: &image::RgbaImage, out: &mut Vec<u8>) {
        let (w, h) = (rgba.width(), rgba.height());
        let px = |x, y| rgba.get_pixel(x, y).0.map(i32::from);
        out.clear();
        for y in 0..h {
            for x in 0..w {
                let [r, g, b, _] = px(x, y);
                out.push((((66 * r + 129 * g + 25 * b + 128) >> 8) + 16) as u8);
            }
        }
        for (cr, cg, cb) in [(-38, -74, 112), (112, -94, -18)] {
            for y in (0..h).step_by(2) {
                for x in (0..w).step_by(2) {
                    let sum: i32 = [(0, 0), (1, 0), (0, 1), (1, 1)]
                        .iter()
                        .map(|&(dx, dy)| {
                            let [r, g, b, _] = px(x + dx, y + dy);
                            cr * r + cg * g + cb * b
                        })
                        .sum();
                    out.push((((sum / 4 + 128) >> 8) + 128).clamp(0, 255) as u8);
                }
            }
        }
    }

    fn iou(a: [f32; 4], b: [f32; 4]) -> f32 {
        let w = (a[2].min(b[2]) - a[0].max(b[0])).max(0.0);
        let h = (a[3].min(b[3]) - a[1].max(b[1])).max(0.0);
        let area = |r: [f32; 4]| (r[2] - r[0]) * (r[3] - r[1]);
        w * h / (area(a) + area(b) - w * h)
    }

    /// The message a 7-byte "10x10 frame" of `layout` fails with.
    fn failure(engine: &mut Engine, layout: FrameLayout) -> String {
        let FromWorker::Result { outcomes, .. } =
            engine.run(9, (10, 10), (layout, &[0; 7]), &[Role::Person], 0.5, || 0.0)
        else {
            panic!("not a result");
        };
        match &outcomes[0].outcome {
            Outcome::Failed { message } => message.clone(),
            other => panic!("{other:?}"),
        }
    }

    fn load(engine: &mut Engine, role: Role, stem: &str) {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../public/models");
        let card = ModelCard::from_json(&std::fs::read_to_string(dir.join(format!("{stem}.json"))).unwrap())
            .unwrap();
        let labels_text = match &card.labels {
            cobotsense_core::models::card::LabelSource::File(f) => {
                Some(std::fs::read_to_string(dir.join(f)).unwrap())
            }
            _ => None,
        };
        let labels = Labels::from_source(&card.labels, labels_text.as_deref()).unwrap();
        let onnx = std::fs::read(dir.join(&card.file)).unwrap();
        engine.load(role, &card, &onnx, labels).unwrap();
    }

    #[test]
    fn a_frame_gets_each_asked_role_and_a_clear_failure_for_a_missing_one() {
        let mut engine = Engine::default();
        load(&mut engine, Role::Person, "person_ssdlite_mbv2");
        let path =
            Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/images/skimage_astronaut.png");
        let rgba = image::open(path).unwrap().to_rgba8();
        let size = (rgba.width() as usize, rgba.height() as usize);
        let clock = std::time::Instant::now();
        let now = || clock.elapsed().as_secs_f64() * 1e3;
        let FromWorker::Result { id, outcomes } = engine.run(
            3,
            size,
            (FrameLayout::Rgba, rgba.as_raw()),
            &[Role::Person, Role::Classify],
            0.5,
            now,
        ) else {
            panic!("not a result");
        };
        assert_eq!(id, 3);
        let Outcome::Detections { detections } = &outcomes[0].outcome else {
            panic!("{:?}", outcomes[0]);
        };
        assert_eq!(detections.len(), 1);
        assert_eq!(detections[0].label, "person");
        // The model alone is most of the role's time, never more.
        assert!(
            outcomes[0].model_ms > 0.0 && outcomes[0].model_ms <= outcomes[0].ms,
            "{:?}",
            outcomes[0]
        );
        assert!(
            matches!(&outcomes[1].outcome, Outcome::Failed { message } if message.contains("no classify model"))
        );
        assert!(failure(&mut engine, FrameLayout::Rgba).contains("pixel buffer"));
        // The same photo as I420 (a video frame's own layout) finds the same person.
        let mut i420 = Vec::new();
        let even = (size.0 & !1, size.1 & !1);
        let cropped = image::imageops::crop_imm(&rgba, 0, 0, even.0 as u32, even.1 as u32).to_image();
        i420_from_rgba(&cropped, &mut i420);
        let FromWorker::Result { outcomes, .. } =
            engine.run(5, even, (FrameLayout::I420, &i420), &[Role::Person], 0.5, now)
        else {
            panic!("not a result");
        };
        let Outcome::Detections {
            detections: from_i420,
        } = &outcomes[0].outcome
        else {
            panic!("{:?}", outcomes[0]);
        };
        assert_eq!(from_i420.len(), 1);
        assert!(iou(from_i420[0].box_xyxy_px, detections[0].box_xyxy_px) > 0.9);
        assert!(failure(&mut engine, FrameLayout::I420).contains("I420 buffer"));
    }
}
