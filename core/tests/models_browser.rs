//! The models compiled to wasm32 and run in headless Chromium: the classifier's top-1 and the person
//! detector's boxes on two reference photos match onnxruntime's (`../shared/testdata/refs/models/`).
//! `wasm-pack test --release --headless --chrome --chromedriver /usr/bin/chromedriver --mode no-install
//! core --test models_browser`
#![cfg(all(target_arch = "wasm32", feature = "models"))]

use cobotsense_core::models::{ClassDetector, ImageClassifier, Labels, ModelCard};
use cobotsense_core::vision::{PackedFrame, PixelFormat};
use wasm_bindgen_test::*;

wasm_bindgen_test_configure!(run_in_browser);

macro_rules! model_file {
    ($name:literal) => {
        include_bytes!(concat!(env!("CARGO_MANIFEST_DIR"), "/../public/models/", $name))
    };
}
macro_rules! image_file {
    ($name:literal) => {
        include_bytes!(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../shared/testdata/images/",
            $name
        ))
    };
}

const CLASSIFIER_CARD: &str = include_str!("../../public/models/efficientnet_lite0.json");
const PERSON_CARD: &str = include_str!("../../public/models/person_ssdlite_mbv2.json");

/// A reference photo with onnxruntime's answers for it (`refs/models/<image>.json`).
struct Case {
    image: &'static [u8],
    top1: usize,
    person: Option<[f32; 4]>,
}

const CASES: [Case; 2] = [
    Case {
        image: image_file!("skimage_astronaut.png"),
        top1: 450,
        person: Some([3.1266, 34.0075, 377.0311, 508.9445]),
    },
    Case {
        image: image_file!("skimage_chelsea.png"),
        top1: 285,
        person: None,
    },
];

fn iou(a: [f32; 4], b: [f32; 4]) -> f32 {
    let w = (a[2].min(b[2]) - a[0].max(b[0])).max(0.0);
    let h = (a[3].min(b[3]) - a[1].max(b[1])).max(0.0);
    let area = |r: [f32; 4]| (r[2] - r[0]) * (r[3] - r[1]);
    w * h / (area(a) + area(b) - w * h)
}

#[wasm_bindgen_test]
fn classifier_and_person_detector_match_onnxruntime_in_the_browser() {
    let labels = Labels::parse(include_str!("../../public/models/imagenet_labels.txt")).unwrap();
    let card = ModelCard::from_json(CLASSIFIER_CARD).unwrap();
    let mut classifier = ImageClassifier::new(&card, model_file!("efficientnet_lite0.onnx"), labels).unwrap();
    let card = ModelCard::from_json(PERSON_CARD).unwrap();
    let labels = Labels::from_source(&card.labels, None).unwrap();
    let mut people = ClassDetector::person(&card, model_file!("person_ssdlite_mbv2.onnx"), labels).unwrap();
    for Case {
        image: bytes,
        top1,
        person,
    } in CASES
    {
        let rgb = image::load_from_memory(bytes).unwrap().to_rgb8();
        let (w, h) = (rgb.width() as usize, rgb.height() as usize);
        let frame = PackedFrame::new(w, h, PixelFormat::Rgb, rgb.as_raw()).unwrap();
        let top = classifier.classify(&frame, 3).unwrap();
        assert_eq!(top[0].id, top1, "{top:?}");
        let found = people.detect(&frame).unwrap();
        match person {
            Some(expected) => {
                assert_eq!(found.len(), 1, "{found:?}");
                assert!(iou(found[0].box_xyxy_px, expected) >= 0.9, "{found:?}");
            }
            None => assert!(found.is_empty(), "{found:?}"),
        }
    }
}
