//! Image classification (seed 004's top-3 labels): frame -> Pillow-exact bilinear resize -> normalise ->
//! tract -> softmax -> top-k with labels. The model is optimised once and reused for every frame.

use super::card::{ModelCard, Output, Scores, Task};
use super::labels::Labels;
use super::network::Network;
use super::output::{Prediction, softmax, top_k};
use super::tensor::ModelInput;
use super::{ModelError, Timed, check_classes};
use crate::vision::ColorFrame;

/// An ImageNet-style classifier (EfficientNet-Lite0 by default; any ONNX classifier with a card).
#[derive(Debug)]
pub struct ImageClassifier {
    card: ModelCard,
    scores: Scores,
    network: Network,
    labels: Labels,
    input: ModelInput,
}

impl ImageClassifier {
    /// Loads the model `onnx` described by `card`, with its `labels`.
    pub fn new(card: &ModelCard, onnx: &[u8], labels: Labels) -> Result<Self, ModelError> {
        card.expect_task(Task::Classify)?;
        let Output::Classifier(output) = &card.output else {
            unreachable!("task checked above")
        };
        let network = Network::load(onnx, &card.input, &[&output.name])?;
        let classes = check_classes(&output.name, &network.output_shapes()[0], 2, &labels)?;
        debug_assert_eq!(classes, labels.len());
        Ok(Self {
            card: card.clone(),
            scores: output.scores,
            network,
            labels,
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

    /// The `top` most probable classes of `frame`.
    pub fn classify(&mut self, frame: &impl ColorFrame, top: usize) -> Result<Vec<Prediction>, ModelError> {
        Ok(self.classify_timed(frame, top, || 0.0)?.value)
    }

    /// [`ImageClassifier::classify`], with the model's own time on the clock `now_ms` (the frame's resize
    /// and the softmax left out).
    pub fn classify_timed(
        &mut self,
        frame: &impl ColorFrame,
        top: usize,
        now_ms: impl Fn() -> f64,
    ) -> Result<Timed<Vec<Prediction>>, ModelError> {
        let tensor = self.input.prepare(frame, &self.card.input);
        let Timed { mut value, model_ms } = self.network.run_timed(tensor, now_ms)?;
        Ok(Timed {
            value: self.predictions(value.swap_remove(0), top),
            model_ms,
        })
    }

    /// The model's raw output for a prepared input tensor (the card's shape).
    pub fn scores(&self, tensor: &[f32]) -> Result<Vec<f32>, ModelError> {
        Ok(self.network.run(tensor)?.swap_remove(0))
    }

    /// The `top` most probable classes for a prepared input tensor.
    pub fn classify_tensor(&self, tensor: &[f32], top: usize) -> Result<Vec<Prediction>, ModelError> {
        Ok(self.predictions(self.scores(tensor)?, top))
    }

    fn predictions(&self, scores: Vec<f32>, top: usize) -> Vec<Prediction> {
        let probs = match self.scores {
            Scores::Logits => softmax(&scores),
            Scores::Probabilities => scores,
        };
        top_k(&probs, top)
            .into_iter()
            .map(|id| Prediction {
                id,
                label: self.labels.name(id),
                prob: probs[id],
            })
            .collect()
    }
}
