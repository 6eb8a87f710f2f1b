//! The worker's models and what it does with a frame: holds one loaded model per role and runs the
//! roles a frame message asks for, each with its own time. Pure (no browser APIs), tested natively.

use cobotsense_core::models::{
    ImageClassifier, Labels, ModelCard, ModelError, ObjectDetector, PersonDetector, output::DEFAULT_TOP,
};
use cobotsense_core::vision::{PackedFrame, PixelFormat};
use cobotsense_core::worker_protocol::{FromWorker, Outcome, Role};

/// A loaded model for one role.
#[derive(Debug)]
enum Loaded {
    /// People only: the detector's "person" class (any detector with one works).
    Person(PersonDetector),
    Classify(ImageClassifier),
    Objects(ObjectDetector),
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
            Role::Person => Loaded::Person(PersonDetector::new(card, onnx, labels)?),
            Role::Classify => Loaded::Classify(ImageClassifier::new(card, onnx, labels)?),
            Role::Objects => Loaded::Objects(ObjectDetector::new(card, onnx, labels)?),
        };
        self.models.retain(|(r, _)| *r != role);
        self.models.push((role, loaded));
        Ok(card.name.clone())
    }

    /// Runs `roles` on an RGBA frame; `now_ms` is the clock the times are taken with.
    pub fn run(
        &mut self,
        id: u64,
        (width, height): (usize, usize),
        rgba: &[u8],
        roles: &[Role],
        threshold: f32,
        now_ms: impl Fn() -> f64,
    ) -> FromWorker {
        let frame = match PackedFrame::new(width, height, PixelFormat::Rgba, rgba) {
            Ok(frame) => frame,
            Err(error) => {
                let failed = |role| {
                    (
                        role,
                        Outcome::Failed {
                            message: error.to_string(),
                        },
                        0.0,
                    )
                };
                return FromWorker::Result {
                    id,
                    outcomes: roles.iter().map(|&role| failed(role)).collect(),
                };
            }
        };
        let mut outcomes = Vec::with_capacity(roles.len());
        for &role in roles {
            let started = now_ms();
            let outcome = match self.models.iter_mut().find(|(r, _)| *r == role) {
                None => Outcome::Failed {
                    message: format!("no {} model is loaded", role.name()),
                },
                Some((_, model)) => match run_one(model, &frame, threshold) {
                    Ok(outcome) => outcome,
                    Err(error) => Outcome::Failed {
                        message: error.to_string(),
                    },
                },
            };
            outcomes.push((role, outcome, now_ms() - started));
        }
        FromWorker::Result { id, outcomes }
    }
}

fn run_one(model: &mut Loaded, frame: &PackedFrame<'_>, threshold: f32) -> Result<Outcome, ModelError> {
    Ok(match model {
        Loaded::Person(detector) => {
            detector.threshold = threshold;
            Outcome::Detections {
                detections: detector.detect(frame)?,
            }
        }
        Loaded::Objects(detector) => {
            detector.threshold = threshold;
            Outcome::Detections {
                detections: detector.detect(frame)?,
            }
        }
        Loaded::Classify(classifier) => Outcome::Labels {
            labels: classifier.classify(frame, DEFAULT_TOP)?,
        },
    })
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;
    use std::path::Path;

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
        let path = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../../shared/testdata/images/skimage_astronaut.png");
        let rgba = image::open(path).unwrap().to_rgba8();
        let size = (rgba.width() as usize, rgba.height() as usize);
        let clock = std::time::Instant::now();
        let now = || clock.elapsed().as_secs_f64() * 1e3;
        let FromWorker::Result { id, outcomes } =
            engine.run(3, size, rgba.as_raw(), &[Role::Person, Role::Classify], 0.5, now)
        else {
            panic!("not a result");
        };
        assert_eq!(id, 3);
        let Outcome::Detections { detections } = &outcomes[0].1 else {
            panic!("{:?}", outcomes[0]);
        };
        assert_eq!(detections.len(), 1);
        assert_eq!(detections[0].label, "person");
        assert!(outcomes[0].2 > 0.0);
        assert!(
            matches!(&outcomes[1].1, Outcome::Failed { message } if message.contains("no classify model"))
        );
        let FromWorker::Result { outcomes, .. } = engine.run(4, (10, 10), &[0; 7], &[Role::Person], 0.5, now)
        else {
            panic!("not a result");
        };
        assert!(matches!(&outcomes[0].1, Outcome::Failed { message } if message.contains("pixel buffer")));
    }
}
