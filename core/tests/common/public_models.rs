//! The three models of `public/models/`, built into the test or bench binary, each loaded with our wasm
//! GEMM kernel (`models::wasm_gemm`) or with tract's own. wasm32 + SIMD128 only (where the kernel is).

use cobotsense_core::models::network::Network;
use cobotsense_core::models::{ClassDetector, ImageClassifier, Labels, ModelCard, wasm_gemm};

macro_rules! public {
    ($name:literal) => {
        include_bytes!(concat!(env!("CARGO_MANIFEST_DIR"), "/../public/models/", $name))
    };
}

fn text(bytes: &'static [u8]) -> &'static str {
    std::str::from_utf8(bytes).expect("public/models texts are UTF-8")
}

fn card(json: &'static [u8]) -> ModelCard {
    ModelCard::from_json(text(json)).expect("public/models cards parse")
}

pub struct Models {
    classifier: ImageClassifier,
    person: ClassDetector,
    objects: ClassDetector,
}

impl Models {
    /// The three, their products run with our kernel (`ours`) or tract's; later loads use ours again.
    pub fn load(ours: bool) -> Self {
        wasm_gemm::use_ours(ours);
        let classifier_card = card(public!("efficientnet_lite0.json"));
        let labels = Labels::parse(text(public!("imagenet_labels.txt"))).expect("ImageNet labels");
        let classifier = ImageClassifier::new(&classifier_card, public!("efficientnet_lite0.onnx"), labels)
            .expect("classifier loads");
        let person_card = card(public!("person_ssdlite_mbv2.json"));
        let labels = Labels::from_source(&person_card.labels, None).expect("person labels");
        let person = ClassDetector::person(&person_card, public!("person_ssdlite_mbv2.onnx"), labels)
            .expect("person detector loads");
        let objects_card = card(public!("ssd_mbv2_oidv4.json"));
        let labels = Labels::from_source(&objects_card.labels, Some(text(public!("oidv4_labelmap.txt"))))
            .expect("OIDv4 labels");
        let objects = ClassDetector::objects(&objects_card, public!("ssd_mbv2_oidv4.onnx"), labels)
            .expect("object detector loads");
        wasm_gemm::use_ours(true);
        Models {
            classifier,
            person,
            objects,
        }
    }

    /// Each network with its name and its input's shape.
    pub fn networks(&self) -> [(&'static str, &Network, [usize; 4]); 3] {
        let shape = |card: &ModelCard| card.input.shape();
        [
            (
                "EfficientNet-Lite0",
                self.classifier.network(),
                shape(self.classifier.card()),
            ),
            (
                "SSDLite person",
                self.person.detector().network(),
                shape(self.person.detector().card()),
            ),
            (
                "SSD OIDv4",
                self.objects.detector().network(),
                shape(self.objects.detector().card()),
            ),
        ]
    }
}
