//! Image models run with tract: the classifier (seed 004's top-3 labels), the SSD person detector that
//! starts and restarts the CAMShift track (seed 002), and the 24-class OIDv4 object detector. Each
//! model comes with a card (`card.rs`) saying how to feed and read it; core takes the bytes and texts,
//! the caller (bridge CLI, browser worker) reads the files. Running them needs the `models` feature
//! (tract); cards, labels, resizing, SSD decoding and the result types are always there.

pub mod card;
#[cfg(all(
    feature = "models",
    any(
        target_arch = "x86_64",
        all(target_arch = "wasm32", target_feature = "simd128")
    )
))]
pub mod channels_last;
#[cfg(feature = "models")]
pub(crate) mod classify;
#[cfg(feature = "models")]
pub mod depthwise;
#[cfg(feature = "models")]
pub(crate) mod detect;
mod error;
#[cfg(feature = "models")]
mod fusion;
#[cfg(feature = "models")]
mod geometry;
#[cfg(feature = "models")]
pub mod image_conv;
#[cfg(feature = "models")]
pub mod isa;
#[cfg(feature = "models")]
mod kernel_op;
#[cfg(feature = "models")]
mod kernels;
pub(crate) mod labels;
#[cfg(feature = "models")]
pub mod network;
pub mod output;
#[cfg(feature = "models")]
mod points;
#[cfg(all(
    feature = "models",
    any(
        target_arch = "x86_64",
        all(target_arch = "wasm32", target_feature = "simd128")
    )
))]
pub mod pointwise;
pub mod resize;
#[cfg(feature = "models")]
mod simd;
pub mod ssd;
pub mod tensor;
#[cfg(all(feature = "models", target_arch = "wasm32", target_feature = "simd128"))]
pub mod wasm_gemm;

pub use card::{ModelCard, Task};
#[cfg(feature = "models")]
pub use classify::ImageClassifier;
#[cfg(feature = "models")]
pub use detect::{ClassDetector, Detector, Pick};
pub use error::ModelError;
pub use labels::Labels;
pub use output::{Detection, NodeTime, OpTime, Prediction, Profile};

/// A model's answer and the time the model itself took, ms (without the frame's preparation or the
/// decoding of its outputs).
#[derive(Debug, Clone, PartialEq)]
pub struct Timed<T> {
    pub value: T,
    pub model_ms: f64,
}

/// Checks an output of `rank` dims whose last one counts classes against `labels`; returns the count.
#[cfg(feature = "models")]
pub(crate) fn check_classes(
    name: &str,
    shape: &[usize],
    rank: usize,
    labels: &Labels,
) -> Result<usize, ModelError> {
    let classes = *shape.last().unwrap_or(&0);
    if shape.len() != rank || shape[0] != 1 {
        let dims = if rank == 2 {
            "[1, classes]"
        } else {
            "[1, anchors, classes]"
        };
        return Err(ModelError::OutputShape {
            name: name.to_owned(),
            expected: dims.to_owned(),
            found: format!("{shape:?}"),
        });
    }
    if classes != labels.len() {
        return Err(ModelError::LabelCount {
            labels: labels.len(),
            outputs: classes,
        });
    }
    Ok(classes)
}
