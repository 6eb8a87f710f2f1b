//! Model cards: the JSON file next to each ONNX model that says how to feed it and how to read it
//! (input name, size, layout, normalisation; labels; what the outputs mean). Parsed once into types, so
//! a card that loads is a card the runtime can use. `docs/models.md` describes the fields.

use serde::Deserialize;

use super::ModelError;

crate::named_enum! {
    /// What the model is for.
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
    pub enum Task("task") {
        Classify = "classify",
        Detect = "detect",
    }
}

/// Memory order of the input tensor.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
pub enum Layout {
    /// `[1, height, width, 3]` (TensorFlow, TFLite).
    #[serde(rename = "NHWC")]
    Nhwc,
    /// `[1, 3, height, width]` (PyTorch, the ONNX model zoo).
    #[serde(rename = "NCHW")]
    Nchw,
}

/// `x = (pixel - mean) / std` per RGB channel, pixels 0..255.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Normalisation {
    pub mean: [f32; 3],
    pub std: [f32; 3],
}

/// The input image tensor.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Input {
    pub name: String,
    pub width: usize,
    pub height: usize,
    pub layout: Layout,
    pub normalisation: Normalisation,
}

impl Input {
    /// The tensor shape the model takes.
    pub fn shape(&self) -> [usize; 4] {
        match self.layout {
            Layout::Nhwc => [1, self.height, self.width, 3],
            Layout::Nchw => [1, 3, self.height, self.width],
        }
    }
}

/// Class names: a labels file next to the card (one per line, line i = output i) or inline.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum LabelSource {
    File(String),
    Inline(Vec<String>),
}

/// How class scores come out of the model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Scores {
    /// Raw logits: softmax (classifier) or sigmoid (detector) gives probabilities.
    Logits,
    /// Already probabilities.
    Probabilities,
}

/// A classifier's output: `[1, classes]`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ClassifierOutput {
    pub name: String,
    pub scores: Scores,
}

/// How an SSD's box output is to be read.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum BoxEncoding {
    /// Normalised `ymin, xmin, ymax, xmax`, already decoded by the graph.
    Corners,
    /// Raw offsets `ty, tx, th, tw` against the TF Object Detection API's 300x300 SSD anchors, divided
    /// by `scales` (y, x, h, w).
    SsdAnchors { scales: [f32; 4] },
}

/// A detector's outputs: boxes `[1, anchors, 4]` and class scores `[1, anchors, classes]`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DetectorOutput {
    pub boxes: String,
    pub box_encoding: BoxEncoding,
    pub scores: String,
    pub score_kind: Scores,
    /// The output column that means "nothing here", never reported.
    pub background_class: Option<usize>,
    /// Boxes overlapping a better one by more than this IoU are dropped (greedy NMS, across classes).
    pub nms_iou: f32,
}

/// What the outputs are.
#[derive(Debug, Clone, PartialEq)]
pub enum Output {
    Classifier(ClassifierOutput),
    Detector(DetectorOutput),
}

/// A parsed model card.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelCard {
    pub name: String,
    /// The ONNX file, relative to the card.
    pub file: String,
    pub input: Input,
    pub labels: LabelSource,
    pub output: Output,
    /// Where the weights come from and under which licence, for people.
    pub source: Option<String>,
    pub licence: Option<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CardFile {
    name: String,
    task: Task,
    file: String,
    input: Input,
    labels: LabelSource,
    output: serde_json::Value,
    #[serde(default)]
    source: Option<String>,
    #[serde(default)]
    licence: Option<String>,
}

impl ModelCard {
    pub fn from_json(text: &str) -> Result<Self, ModelError> {
        let card: CardFile = serde_json::from_str(text).map_err(|e| ModelError::Card(e.to_string()))?;
        let bad = |e: serde_json::Error| ModelError::Card(format!("output: {e}"));
        let output = match card.task {
            Task::Classify => Output::Classifier(serde_json::from_value(card.output).map_err(bad)?),
            Task::Detect => Output::Detector(serde_json::from_value(card.output).map_err(bad)?),
        };
        let input = &card.input;
        if !(1..=4096).contains(&input.width) || !(1..=4096).contains(&input.height) {
            return Err(ModelError::Card(format!(
                "input size {}x{} is not 1..=4096 px per side",
                input.width, input.height
            )));
        }
        if input
            .normalisation
            .std
            .iter()
            .any(|s| !s.is_finite() || *s == 0.0)
            || input.normalisation.mean.iter().any(|m| !m.is_finite())
        {
            return Err(ModelError::Card(
                "normalisation mean must be finite and std finite and non-zero".into(),
            ));
        }
        if let Output::Detector(detector) = &output
            && !(0.0..=1.0).contains(&detector.nms_iou)
        {
            return Err(ModelError::Card(format!(
                "nms_iou {} is not in 0..=1",
                detector.nms_iou
            )));
        }
        Ok(Self {
            name: card.name,
            file: card.file,
            input: card.input,
            labels: card.labels,
            output,
            source: card.source,
            licence: card.licence,
        })
    }

    pub fn task(&self) -> Task {
        match self.output {
            Output::Classifier(_) => Task::Classify,
            Output::Detector(_) => Task::Detect,
        }
    }

    pub fn expect_task(&self, expected: Task) -> Result<(), ModelError> {
        if self.task() == expected {
            Ok(())
        } else {
            Err(ModelError::WrongTask {
                expected: expected.name(),
                found: self.task().name(),
            })
        }
    }
}
