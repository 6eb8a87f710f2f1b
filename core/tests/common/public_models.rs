//! The three models of `public/models/`, built into the test or bench binary, each loaded with our 1x1
//! convolution op (`models::pointwise`) and our wasm GEMM kernel (`models::wasm_gemm`) or with tract's
//! own, in any mix. wasm32 + SIMD128 only (where the GEMM kernel is).

use cobotsense_core::models::network::Network;
use cobotsense_core::models::{ClassDetector, ImageClassifier, Labels, ModelCard, pointwise, wasm_gemm};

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

/// Which of our kernels the models run with: each one ours or tract's.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Kernels {
    /// Our 1x1 convolution op in place of tract's products.
    pub pointwise: bool,
    /// Our GEMM kernel in tract's products.
    pub gemm: bool,
}

impl Kernels {
    /// Both ours: the worker's models.
    pub const OURS: Self = Self {
        pointwise: true,
        gemm: true,
    };
    /// tract's products, with our GEMM kernel.
    pub const GEMM: Self = Self {
        pointwise: false,
        gemm: true,
    };
    /// tract's own.
    pub const TRACTS: Self = Self {
        pointwise: false,
        gemm: false,
    };
}

pub struct Models {
    classifier: ImageClassifier,
    person: ClassDetector,
    objects: ClassDetector,
}

impl Models {
    /// The three, run with `kernels`; later loads use ours again.
    pub fn load(kernels: Kernels) -> Self {
        pointwise::use_ours(kernels.pointwise);
        wasm_gemm::use_ours(kernels.gemm);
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
        pointwise::use_ours(true);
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
