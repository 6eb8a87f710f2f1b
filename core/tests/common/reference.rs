//! Comparisons with onnxruntime's reference outputs (`tests/data/refs/models/`), native and wasm.
//! Needs the including test's `npy` module (`common/npy.rs`).

use cobotsense_core::models::ImageClassifier;

/// Largest |a - b| over the pairs.
pub fn max_abs_diff(a: &[f32], b: &[f32]) -> f32 {
    a.iter().zip(b).map(|(a, b)| (a - b).abs()).fold(0.0, f32::max)
}

/// The classifier's logits on onnxruntime's own input tensor (`<stem>.cls_in.npy`) are within 1e-4 of
/// onnxruntime's (`<stem>.cls_logits.npy`).
pub fn assert_logits_match(classifier: &ImageClassifier, stem: &str, input_npy: &[u8], logits_npy: &[u8]) {
    let (shape, input) = super::npy::read_f32(input_npy);
    assert_eq!(shape, [1, 224, 224, 3], "{stem}");
    let (_, expected) = super::npy::read_f32(logits_npy);
    let logits = classifier.scores(&input).unwrap();
    assert_eq!(logits.len(), expected.len(), "{stem}");
    let diff = max_abs_diff(&logits, &expected);
    assert!(diff <= 1e-4, "{stem}: max |logit diff| {diff}");
}
