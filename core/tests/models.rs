//! The models against onnxruntime's reference outputs (`tests/data/refs/models/`): logits from
//! the exact reference input tensors, our Pillow-exact resize against those tensors, top-1 and person
//! boxes end to end from the image files, the OIDv4 detector's detections, the SSD anchors against the
//! shipped ones, and clear errors for mismatched models, cards and labels.
#![cfg(all(not(target_arch = "wasm32"), feature = "models"))]
#![cfg(test)]

#[path = "common/npy.rs"]
mod npy;
#[path = "common/reference.rs"]
mod reference;

use std::path::{Path, PathBuf};

use cobotsense_core::models::ssd::ssd300_anchors;
use cobotsense_core::models::{
    ClassDetector, Detection, ImageClassifier, Labels, ModelCard, ModelError, card::LabelSource,
};
use cobotsense_core::vision::{PackedFrame, PixelFormat};
use serde_json::Value;

fn models_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../public/models")
}

#[path = "../../tests/support/testdata.rs"]
mod testdata;

fn refs_dir() -> PathBuf {
    testdata::path("refs/models")
}

fn images_dir() -> PathBuf {
    testdata::path("images")
}

fn read(path: &Path) -> Vec<u8> {
    std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e} (run scripts/models.sh)", path.display()))
}

/// Card, ONNX bytes and labels of the model whose card is `public/models/<stem>.json`.
fn model(stem: &str) -> (ModelCard, Vec<u8>, Labels) {
    let dir = models_dir();
    let card =
        ModelCard::from_json(&String::from_utf8(read(&dir.join(format!("{stem}.json")))).unwrap()).unwrap();
    let labels_text = match &card.labels {
        LabelSource::File(file) => Some(String::from_utf8(read(&dir.join(file))).unwrap()),
        LabelSource::Inline(_) => None,
    };
    let labels = Labels::from_source(&card.labels, labels_text.as_deref()).unwrap();
    let onnx = read(&dir.join(&card.file));
    (card, onnx, labels)
}

/// The reference images: (stem, RGB pixels, width, height).
fn images() -> Vec<(String, Vec<u8>, usize, usize)> {
    let mut paths: Vec<PathBuf> = std::fs::read_dir(images_dir())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "png" || e == "jpg"))
        .collect();
    paths.sort();
    paths
        .into_iter()
        .map(|path| {
            let rgb = image::open(&path).unwrap().to_rgb8();
            let (w, h) = (rgb.width() as usize, rgb.height() as usize);
            let stem = path.file_stem().unwrap().to_string_lossy().into_owned();
            (stem, rgb.into_raw(), w, h)
        })
        .collect()
}

fn reference(stem: &str, suffix: &str) -> Value {
    serde_json::from_slice(&read(&refs_dir().join(format!("{stem}{suffix}")))).unwrap()
}

fn iou(a: [f32; 4], b: [f64; 4]) -> f64 {
    let a = a.map(f64::from);
    let w = (a[2].min(b[2]) - a[0].max(b[0])).max(0.0);
    let h = (a[3].min(b[3]) - a[1].max(b[1])).max(0.0);
    let area = |r: [f64; 4]| (r[2] - r[0]) * (r[3] - r[1]);
    w * h / (area(a) + area(b) - w * h)
}

fn reference_box(value: &Value) -> [f64; 4] {
    let v: Vec<f64> = value["box_xyxy_px"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    [v[0], v[1], v[2], v[3]]
}

/// Every reference box is found by one of ours with IoU >= 0.9 and the same label, and we report
/// nothing the reference does not.
fn assert_same_detections(
    stem: &str,
    ours: &[Detection],
    theirs: &[Value],
    label: impl Fn(&Value) -> String,
) {
    assert_eq!(
        ours.len(),
        theirs.len(),
        "{stem}: ours {ours:?} vs reference {theirs:?}"
    );
    for expected in theirs {
        let best = ours
            .iter()
            .filter(|d| d.label == label(expected))
            .map(|d| iou(d.box_xyxy_px, reference_box(expected)))
            .fold(0.0, f64::max);
        assert!(
            best >= 0.9,
            "{stem}: {expected} matched with IoU {best:.3} only; ours {ours:?}"
        );
    }
}

#[test]
fn classifier_logits_match_onnxruntime_on_the_reference_tensors() {
    let (card, onnx, labels) = model("efficientnet_lite0");
    let classifier = ImageClassifier::new(&card, &onnx, labels).unwrap();
    for (stem, ..) in images() {
        let input = read(&refs_dir().join(format!("{stem}.cls_in.npy")));
        let logits = read(&refs_dir().join(format!("{stem}.cls_logits.npy")));
        reference::assert_logits_match(&classifier, &stem, &input, &logits);
    }
}

/// The profile runs the same plan node by node: a fake clock ticking 1 ms per reading gives every node
/// exactly 1 ms, so the kinds' node counts and times add up to the plan's nodes.
#[test]
fn a_profile_accounts_for_every_node_of_the_plan() {
    let (card, onnx, labels) = model("efficientnet_lite0");
    let classifier = ImageClassifier::new(&card, &onnx, labels).unwrap();
    let tensor = vec![0.0f32; 224 * 224 * 3];
    let ticks = std::cell::Cell::new(0.0);
    let clock = || {
        ticks.set(ticks.get() + 1.0);
        ticks.get()
    };
    let profile = classifier
        .network()
        .profile(&tensor, 2, usize::MAX, clock)
        .unwrap();
    let kinds = &profile.kinds;
    let nodes: usize = kinds.iter().map(|k| k.nodes).sum();
    assert!(
        kinds
            .iter()
            .any(|k| k.kind == cobotsense_core::models::depthwise::OP_NAME && k.nodes == 16),
        "{kinds:?}"
    );
    for kind in kinds {
        assert_eq!(kind.ms_per_run, kind.nodes as f64, "{kind:?}");
    }
    assert!(kinds.windows(2).all(|w| w[0].ms_per_run >= w[1].ms_per_run));
    assert!(nodes > 50, "{nodes} nodes");
    // Every node on its own (all asked for), 1 ms each on this clock, named, with tract's description
    // of a product; asked for 5, the 5 slowest.
    assert_eq!(profile.slowest.len(), nodes);
    assert!(
        profile
            .slowest
            .iter()
            .all(|n| n.ms_per_run == 1.0 && !n.name.is_empty())
    );
    let top = classifier.network().profile(&tensor, 2, 5, clock).unwrap();
    assert_eq!(top.slowest.len(), 5);
    let product = profile.slowest.iter().find(|n| n.kind == "OptMatMul");
    assert!(
        product.is_some_and(|n| n.detail.contains("Mult: m:")),
        "{:?}",
        profile.slowest
    );
}

#[test]
fn our_resize_gives_pillows_input_tensor() {
    let (card, ..) = model("efficientnet_lite0");
    let mut input = cobotsense_core::models::tensor::ModelInput::default();
    for (stem, pixels, w, h) in images() {
        let frame = PackedFrame::new(w, h, PixelFormat::Rgb, &pixels).unwrap();
        let tensor = input.prepare(&frame, &card.input);
        let (_, expected) = npy::read_f32(&read(&refs_dir().join(format!("{stem}.cls_in.npy"))));
        let diffs: Vec<f32> = tensor.iter().zip(&expected).map(|(a, b)| (a - b).abs()).collect();
        let max = diffs.iter().copied().fold(0.0, f32::max);
        let off = diffs.iter().filter(|d| **d > 1e-6).count();
        if stem.starts_with("skimage") {
            // PNG: the same pixels in, so the same pixels out, to float rounding.
            assert!(max <= 1e-6, "{stem}: max diff {max}, {off} values off");
        } else {
            // JPEG: libjpeg-turbo (Pillow) and the image crate's decoder round chroma upsampling
            // differently: a quarter of the values differ by a level, none by more than 3.
            let mean = diffs.iter().sum::<f32>() / diffs.len() as f32;
            assert!(max <= 3.0 / 127.5 + 1e-6, "{stem}: max diff {max}");
            assert!(mean <= 0.5 / 127.5, "{stem}: mean diff {mean}, {off} values off");
        }
    }
}

/// Natively the blocks' depthwise convolutions run channels-last between their 1x1 convolutions
/// (`models::channels_last`), the large stride-1 planes' excepted; the outputs are checked against
/// onnxruntime's by the tests around this one.
#[cfg(target_arch = "x86_64")]
#[test]
fn the_blocks_depthwise_convolutions_run_channels_last() {
    let (card, onnx, labels) = model("person_ssdlite_mbv2");
    let people = cobotsense_core::models::Detector::new(&card, &onnx, labels).unwrap();
    let tensor = vec![0.0f32; 300 * 300 * 3];
    let ticks = std::cell::Cell::new(0.0);
    let clock = || {
        ticks.set(ticks.get() + 1.0);
        ticks.get()
    };
    let nodes = people
        .network()
        .profile(&tensor, 1, usize::MAX, clock)
        .unwrap()
        .slowest;
    let depthwise = |layout: &str| {
        nodes
            .iter()
            .filter(|n| n.kind == cobotsense_core::models::depthwise::OP_NAME && n.detail.starts_with(layout))
            .count()
    };
    let expansions = nodes
        .iter()
        .filter(|n| n.detail.contains("ChannelsFirst -> ChannelsLast"))
        .count();
    let projections = nodes
        .iter()
        .filter(|n| n.detail.contains("ChannelsLast -> ChannelsFirst"))
        .count();
    // 33 depthwise convolutions: the first (after the channels-last image convolution) and those of
    // the SSD heads were channels-last already or stay as they are; the blocks' all but the 75x75 one.
    assert!(
        depthwise("ChannelsLast") >= 16,
        "{:?}",
        nodes.iter().map(|n| &n.detail).collect::<Vec<_>>()
    );
    assert!(depthwise("ChannelsFirst") >= 1);
    assert!(
        expansions >= 15 && projections >= 15,
        "{expansions} expansions, {projections} projections"
    );
}

#[test]
fn classifier_top1_and_person_boxes_match_onnxruntime_end_to_end() {
    let (card, onnx, labels) = model("efficientnet_lite0");
    let mut classifier = ImageClassifier::new(&card, &onnx, labels).unwrap();
    let (card, onnx, labels) = model("person_ssdlite_mbv2");
    let mut people = ClassDetector::person(&card, &onnx, labels).unwrap();
    for (stem, pixels, w, h) in images() {
        let frame = PackedFrame::new(w, h, PixelFormat::Rgb, &pixels).unwrap();
        let expected = reference(&stem, ".json");
        let top = classifier.classify(&frame, 3).unwrap();
        assert_eq!(top.len(), 3);
        assert_eq!(
            top[0].id as u64,
            expected["top5"][0]["id"].as_u64().unwrap(),
            "{stem}: {top:?}"
        );
        let found = people.detect(&frame).unwrap();
        let theirs = expected["people"].as_array().unwrap();
        assert_same_detections(&stem, &found, theirs, |_| "person".into());
    }
}

#[test]
fn object_detector_matches_onnxruntime_end_to_end() {
    let (card, onnx, labels) = model("ssd_mbv2_oidv4");
    let mut objects = ClassDetector::objects(&card, &onnx, labels).unwrap();
    for (stem, pixels, w, h) in images() {
        let frame = PackedFrame::new(w, h, PixelFormat::Rgb, &pixels).unwrap();
        let expected = reference(&stem, ".oid.json");
        let found = objects.detect(&frame).unwrap();
        let theirs = expected["detections"].as_array().unwrap();
        assert_same_detections(&stem, &found, theirs, |d| d["label"].as_str().unwrap().to_owned());
    }
}

#[test]
fn generated_ssd_anchors_are_the_shipped_ones() {
    let path = testdata::path("models/ssd300_anchors_yxyx.npy");
    let (shape, shipped) = npy::read_f32(&read(&path));
    assert_eq!(shape, [1917, 4]);
    for (i, (anchor, yxyx)) in ssd300_anchors().iter().zip(shipped.chunks_exact(4)).enumerate() {
        let ours = [
            anchor.y - anchor.h / 2.0,
            anchor.x - anchor.w / 2.0,
            anchor.y + anchor.h / 2.0,
            anchor.x + anchor.w / 2.0,
        ];
        let diff = reference::max_abs_diff(&ours, yxyx);
        assert!(diff < 1e-5, "anchor {i}: ours {ours:?}, shipped {yxyx:?}");
    }
}

#[test]
fn mismatched_models_cards_and_labels_are_clear_errors() {
    let (classifier_card, classifier_onnx, imagenet) = model("efficientnet_lite0");
    let (person_card, person_onnx, person_labels) = model("person_ssdlite_mbv2");
    // A detector card on the classifier's file: the input size is not the file's.
    let error = ClassDetector::person(&person_card, &classifier_onnx, person_labels.clone()).unwrap_err();
    assert!(matches!(error, ModelError::InputShape { .. }), "{error}");
    assert!(
        error.to_string().contains("[1, 224, 224, 3]"),
        "says what the file has: {error}"
    );
    // An output the file does not have.
    let mut renamed = classifier_card.clone();
    if let cobotsense_core::models::card::Output::Classifier(output) = &mut renamed.output {
        output.name = "probabilities".into();
    }
    let error = ImageClassifier::new(&renamed, &classifier_onnx, imagenet.clone()).unwrap_err();
    assert!(matches!(error, ModelError::NoSuchOutput { .. }), "{error}");
    assert!(
        error.to_string().contains("logits"),
        "names the outputs it has: {error}"
    );
    // A classifier card on a detector.
    let error = ImageClassifier::new(&person_card, &person_onnx, imagenet.clone()).unwrap_err();
    assert!(matches!(error, ModelError::WrongTask { .. }), "{error}");
    // The wrong layout for the file.
    let mut nchw = classifier_card.clone();
    nchw.input.layout = cobotsense_core::models::card::Layout::Nchw;
    let error = ImageClassifier::new(&nchw, &classifier_onnx, imagenet.clone()).unwrap_err();
    assert!(matches!(error, ModelError::InputShape { .. }), "{error}");
    // Labels that do not fit the outputs.
    let error = ImageClassifier::new(&classifier_card, &classifier_onnx, person_labels).unwrap_err();
    assert!(
        matches!(
            error,
            ModelError::LabelCount {
                labels: 2,
                outputs: 1000
            }
        ),
        "{error}"
    );
    // Not an ONNX file at all.
    let error = ImageClassifier::new(&classifier_card, b"GIF89a not a model", imagenet).unwrap_err();
    assert!(matches!(error, ModelError::Onnx(_)), "{error}");
    // Cards with mistakes.
    for (text, says) in [
        ("{", "not valid"),
        (r#"{"name":"x","task":"segment"}"#, "segment"),
        (
            &std::fs::read_to_string(models_dir().join("efficientnet_lite0.json"))
                .unwrap()
                .replace("\"std\": [127.5, 127.5, 127.5]", "\"std\": [0, 1, 1]"),
            "std",
        ),
    ] {
        let error = ModelCard::from_json(text).unwrap_err();
        assert!(error.to_string().contains(says), "{text}: {error}");
    }
}
