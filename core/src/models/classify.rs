//! Image classification (seed 004's top-3 labels): frame -> Pillow-exact bilinear resize -> normalise ->
//! tract -> softmax -> top-k with labels. The model is optimised once and reused for every frame.

use serde::Serialize;

use super::card::{ModelCard, Output, Scores, Task};
use super::labels::Labels;
use super::network::Network;
use super::resize::Resizer;
use super::tensor::fill_input;
use super::{ModelError, check_classes};
use crate::vision::ColorFrame;

/// Default number of labels reported (seed 004: top-3).
pub const DEFAULT_TOP: usize = 3;

/// One class and its probability.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Prediction {
    pub id: usize,
    pub label: String,
    pub prob: f32,
}

/// Probabilities from logits, computed stably (max subtracted first).
pub fn softmax(logits: &[f32]) -> Vec<f32> {
    let max = logits.iter().copied().fold(f32::NEG_INFINITY, f32::max);
    let exp: Vec<f32> = logits.iter().map(|&l| (l - max).exp()).collect();
    let total: f32 = exp.iter().sum();
    exp.into_iter().map(|e| e / total).collect()
}

/// Indices of the `k` largest values, largest first (ties: lower index first). NaN counts as smallest.
pub fn top_k(values: &[f32], k: usize) -> Vec<usize> {
    let mut order: Vec<usize> = (0..values.len()).collect();
    let key = |i: usize| {
        if values[i].is_nan() {
            f32::NEG_INFINITY
        } else {
            values[i]
        }
    };
    order.sort_by(|&a, &b| key(b).total_cmp(&key(a)).then(a.cmp(&b)));
    order.truncate(k);
    order
}

/// An ImageNet-style classifier (EfficientNet-Lite0 by default; any ONNX classifier with a card).
#[derive(Debug)]
pub struct ImageClassifier {
    card: ModelCard,
    scores: Scores,
    network: Network,
    labels: Labels,
    resizer: Resizer,
    rgb: Vec<u8>,
    tensor: Vec<f32>,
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
            resizer: Resizer::new(),
            rgb: Vec::new(),
            tensor: Vec::new(),
        })
    }

    pub fn card(&self) -> &ModelCard {
        &self.card
    }

    /// The `top` most probable classes of `frame`.
    pub fn classify(&mut self, frame: &impl ColorFrame, top: usize) -> Result<Vec<Prediction>, ModelError> {
        let input = &self.card.input;
        self.resizer
            .resize(frame, input.width, input.height, &mut self.rgb);
        let mut tensor = std::mem::take(&mut self.tensor);
        fill_input(&self.rgb, input, &mut tensor);
        let result = self.classify_tensor(&tensor, top);
        self.tensor = tensor;
        result
    }

    /// The model's raw output for a prepared input tensor (the card's shape).
    pub fn scores(&self, tensor: &[f32]) -> Result<Vec<f32>, ModelError> {
        Ok(self.network.run(tensor)?.swap_remove(0))
    }

    /// The `top` most probable classes for a prepared input tensor.
    pub fn classify_tensor(&self, tensor: &[f32], top: usize) -> Result<Vec<Prediction>, ModelError> {
        let scores = self.scores(tensor)?;
        let probs = match self.scores {
            Scores::Logits => softmax(&scores),
            Scores::Probabilities => scores,
        };
        Ok(top_k(&probs, top)
            .into_iter()
            .map(|id| Prediction {
                id,
                label: self.labels.name(id),
                prob: probs[id],
            })
            .collect())
    }
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn softmax_is_a_distribution_ordered_like_its_logits(
            logits in proptest::collection::vec(-80f32..80.0, 1..50)
        ) {
            let probs = softmax(&logits);
            prop_assert!((probs.iter().sum::<f32>() - 1.0).abs() < 1e-4);
            let best = top_k(&logits, 1)[0];
            prop_assert_eq!(top_k(&probs, 1)[0], best);
            prop_assert!(probs.iter().all(|p| (0.0..=1.0).contains(p)));
        }
    }

    #[test]
    fn top_k_sorts_descending_and_handles_short_input() {
        assert_eq!(top_k(&[0.1, 0.7, f32::NAN, 0.2], 3), [1, 3, 0]);
        assert_eq!(top_k(&[1.0], 3), [0]);
    }
}
