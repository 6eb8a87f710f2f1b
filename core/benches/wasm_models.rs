//! The three image models on wasm32 + SIMD128 (the worker's build), each with our GEMM kernel
//! (`models::wasm_gemm`) and with tract's own, side by side in one V8, with wasm-bindgen-test's Criterion:
//! `cargo bench -p cobotsense-core --target wasm32-unknown-unknown --bench wasm_models` (runs in Node).
//! The browser figures against onnxruntime-web are `scripts/bench_models_browser.sh`'s; natively this
//! file is empty.
#![cfg(all(target_arch = "wasm32", target_feature = "simd128", feature = "models"))]

mod wasm {
    use std::hint::black_box;
    use std::time::Duration;

    use cobotsense_core::models::network::Network;
    use cobotsense_core::models::{ClassDetector, ImageClassifier, Labels, ModelCard, wasm_gemm};
    use wasm_bindgen_test::{Criterion, wasm_bindgen_bench};

    macro_rules! public {
        ($name:literal) => {
            include_bytes!(concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../public/models/",
                $name
            ))
        };
    }

    fn card(json: &[u8]) -> ModelCard {
        ModelCard::from_json(std::str::from_utf8(json).expect("card is UTF-8")).expect("card parses")
    }

    /// Times `network` on a fixed input of its card's shape, as `label`.
    fn time(c: &mut Criterion, label: &str, network: &Network, card: &ModelCard) {
        let input: Vec<f32> = (0..card.input.shape().iter().product::<usize>())
            .map(|i| ((i * 7919) % 255) as f32 / 127.5 - 1.0)
            .collect();
        c.bench_function(label, |b| b.iter(|| black_box(network.run(black_box(&input)))));
    }

    /// Each model loaded twice, then timed with ours and with tract's kernel in turn.
    #[wasm_bindgen_bench]
    fn models(c: &mut Criterion) {
        *c = std::mem::take(c)
            .sample_size(10)
            .warm_up_time(Duration::from_secs(1))
            .measurement_time(Duration::from_secs(8));
        let classifier_card = card(public!("efficientnet_lite0.json"));
        let person_card = card(public!("person_ssdlite_mbv2.json"));
        let objects_card = card(public!("ssd_mbv2_oidv4.json"));
        let imagenet = std::str::from_utf8(public!("imagenet_labels.txt")).expect("labels are UTF-8");
        let oidv4 = std::str::from_utf8(public!("oidv4_labelmap.txt")).expect("labels are UTF-8");
        for ours in [true, false] {
            wasm_gemm::use_ours(ours);
            let kernel = if ours { "our 4x8 kernel" } else { "tract's kernel" };
            let labels = Labels::parse(imagenet).expect("labels");
            let classifier =
                ImageClassifier::new(&classifier_card, public!("efficientnet_lite0.onnx"), labels)
                    .expect("classifier loads");
            let labels = Labels::from_source(&person_card.labels, None).expect("labels");
            let person = ClassDetector::person(&person_card, public!("person_ssdlite_mbv2.onnx"), labels)
                .expect("person detector loads");
            let labels = Labels::from_source(&objects_card.labels, Some(oidv4)).expect("labels");
            let objects = ClassDetector::objects(&objects_card, public!("ssd_mbv2_oidv4.onnx"), labels)
                .expect("object detector loads");
            time(
                c,
                &format!("EfficientNet-Lite0, {kernel}"),
                classifier.network(),
                &classifier_card,
            );
            time(
                c,
                &format!("SSDLite person, {kernel}"),
                person.detector().network(),
                &person_card,
            );
            time(
                c,
                &format!("SSD OIDv4, {kernel}"),
                objects.detector().network(),
                &objects_card,
            );
        }
        wasm_gemm::use_ours(true);
    }
}
