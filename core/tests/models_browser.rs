//! The models compiled to wasm32 and run in headless Chromium: the classifier's logits on onnxruntime's
//! own input tensors, its top-1 and the person detector's boxes on two reference photos match
//! onnxruntime's (`tests/data/refs/models/`); our GEMM kernel (`models::wasm_gemm`) runs every
//! fused op of tract's as tract's reference kernel defines it, and the three models give tract's own
//! kernel's outputs with it, and with our 1x1 convolution op (`models::pointwise`) too.
//! `wasm-pack test --release --headless --chrome --chromedriver /usr/bin/chromedriver --mode no-install
//! core --test models_browser`
#![cfg(all(target_arch = "wasm32", feature = "models"))]
#![cfg(test)]

use cobotsense_core::models::{ClassDetector, ImageClassifier, Labels, ModelCard};
use cobotsense_core::vision::{PackedFrame, PixelFormat};
use wasm_bindgen_test::*;

#[path = "common/npy.rs"]
mod npy;
#[path = "common/reference.rs"]
mod reference;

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
            "/../tests/data/images/",
            $name
        ))
    };
}

macro_rules! reference_file {
    ($name:literal) => {
        include_bytes!(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../tests/data/refs/models/",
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

#[wasm_bindgen_test]
fn classifier_logits_match_onnxruntime_on_its_input_tensors_in_the_browser() {
    let labels = Labels::parse(include_str!("../../public/models/imagenet_labels.txt")).unwrap();
    let card = ModelCard::from_json(CLASSIFIER_CARD).unwrap();
    let classifier = ImageClassifier::new(&card, model_file!("efficientnet_lite0.onnx"), labels).unwrap();
    let references: [(&str, &[u8], &[u8]); 2] = [
        (
            "skimage_astronaut",
            reference_file!("skimage_astronaut.cls_in.npy"),
            reference_file!("skimage_astronaut.cls_logits.npy"),
        ),
        (
            "skimage_chelsea",
            reference_file!("skimage_chelsea.cls_in.npy"),
            reference_file!("skimage_chelsea.cls_logits.npy"),
        ),
    ];
    for (stem, input, logits) in references {
        reference::assert_logits_match(&classifier, stem, input, logits);
    }
}

#[cfg(target_feature = "simd128")]
#[path = "common/public_models.rs"]
mod public_models;

#[cfg(target_feature = "simd128")]
mod gemm {
    //! `models::wasm_gemm`: each fused op on one tile against a scalar reference written from tract's
    //! generic kernel's definitions, and the three models with our kernel against tract's own.

    use super::public_models::{Kernels, Models};
    use super::*;
    use cobotsense_core::models::network::Network;
    use cobotsense_core::models::wasm_gemm::{COLS, KERNEL_NAME, ROWS, run_tile};
    use cobotsense_core::models::{NodeTime, pointwise};
    use tract_onnx::prelude::tract_linalg::mmm::{FusedKerSpec, OutputStoreKer, RoundingPolicy};

    type Tile = [[f32; COLS]; ROWS];

    /// Deterministic values in [-2, 2), some of them exactly 0 (for the comparisons' ties).
    fn values(seed: u32, n: usize) -> Vec<f32> {
        let mut state = seed.wrapping_mul(2_654_435_761).wrapping_add(1);
        (0..n)
            .map(|_| {
                state ^= state << 13;
                state ^= state >> 17;
                state ^= state << 5;
                if state.is_multiple_of(11) {
                    0.0
                } else {
                    (state % 4096) as f32 / 1024.0 - 2.0
                }
            })
            .collect()
    }

    /// A·B over `k` in the kernel's order (k ascending, multiply then add), A packed [k][4], B [k][8].
    fn product(k: usize, a: &[f32], b: &[f32]) -> Tile {
        let mut c = [[0.0; COLS]; ROWS];
        for i in 0..k {
            for (r, row) in c.iter_mut().enumerate() {
                for (col, v) in row.iter_mut().enumerate() {
                    *v += a[ROWS * i + r] * b[COLS * i + col];
                }
            }
        }
        c
    }

    /// Runs `ops` after `Clear` + the product, then stores with `row_stride` / `col_stride` (floats).
    fn run(
        k: usize,
        a: &[f32],
        b: &[f32],
        ops: &[FusedKerSpec<f32>],
        row_stride: usize,
        col_stride: usize,
    ) -> Tile {
        let mut c = vec![f32::NAN; row_stride * (ROWS - 1) + col_stride * (COLS - 1) + 1];
        let store = OutputStoreKer {
            ptr: c.as_mut_ptr() as *mut u8,
            row_byte_stride: 4 * row_stride as isize,
            col_byte_stride: 4 * col_stride as isize,
            item_size: 4,
        };
        let mut list = vec![
            FusedKerSpec::Clear,
            FusedKerSpec::AddMatMul {
                k,
                pa: a.as_ptr() as *const u8,
                pb: b.as_ptr() as *const u8,
                packing: 0,
            },
        ];
        list.extend_from_slice(ops);
        list.extend([FusedKerSpec::Store(store), FusedKerSpec::Done]);
        // SAFETY: `a`, `b` and `store` above are live buffers of the tile's size for this call.
        assert_eq!(unsafe { run_tile(&list) }, 0);
        let mut tile = [[0.0; COLS]; ROWS];
        for (r, row) in tile.iter_mut().enumerate() {
            for (col, v) in row.iter_mut().enumerate() {
                *v = c[r * row_stride + col * col_stride];
            }
        }
        tile
    }

    fn min(a: f32, b: f32) -> f32 {
        if a < b { a } else { b }
    }
    fn max(a: f32, b: f32) -> f32 {
        if a > b { a } else { b }
    }

    #[wasm_bindgen_test]
    fn every_fused_op_matches_the_reference_in_every_store_layout() {
        let (k, a, b) = (37, values(1, 37 * ROWS), values(2, 37 * COLS));
        let rows = values(3, ROWS);
        let cols = values(4, COLS);
        let s = 0.375;
        let d = values(5, ROWS * COLS);
        let d_store = |d: &[f32]| OutputStoreKer {
            ptr: d.as_ptr() as *mut u8,
            row_byte_stride: 4 * COLS as isize,
            col_byte_stride: 4,
            item_size: 4,
        };
        let d_strided = values(6, 3 * ROWS * COLS);
        let d_strided_store = OutputStoreKer {
            ptr: d_strided.as_ptr() as *mut u8,
            row_byte_stride: 4,
            col_byte_stride: 4 * 3 * ROWS as isize,
            item_size: 4,
        };
        type Reference = Box<dyn Fn(usize, usize, f32) -> f32>;
        let (r_, c_) = (rows.clone(), cols.clone());
        let per_row = move |f: fn(f32, f32) -> f32| -> Reference {
            let rows = r_.clone();
            Box::new(move |r, _, acc| f(rows[r], acc))
        };
        let per_col = move |f: fn(f32, f32) -> f32| -> Reference {
            let cols = c_.clone();
            Box::new(move |_, c, acc| f(cols[c], acc))
        };
        let scalar = |f: fn(f32, f32) -> f32| -> Reference { Box::new(move |_, _, acc| f(s, acc)) };
        let (rp, cp) = (rows.as_ptr(), cols.as_ptr());
        let (d2, ds2) = (d.clone(), d_strided.clone());
        let (r2, c2) = (rows.clone(), cols.clone());
        let qscale = 1_234_567_f32 * 2f32.powi(-(31 + 3));
        let cases: Vec<(&str, Vec<FusedKerSpec<f32>>, Reference)> = vec![
            ("product alone", vec![], Box::new(|_, _, acc| acc)),
            ("scalar min", vec![FusedKerSpec::ScalarMin(s)], scalar(min)),
            ("scalar max", vec![FusedKerSpec::ScalarMax(s)], scalar(max)),
            (
                "scalar add",
                vec![FusedKerSpec::ScalarAdd(s)],
                scalar(|m, a| m + a),
            ),
            (
                "scalar mul",
                vec![FusedKerSpec::ScalarMul(s)],
                scalar(|m, a| m * a),
            ),
            (
                "scalar sub",
                vec![FusedKerSpec::ScalarSub(s)],
                scalar(|m, a| m - a),
            ),
            (
                "scalar sub flipped",
                vec![FusedKerSpec::ScalarSubF(s)],
                scalar(|m, a| a - m),
            ),
            (
                "leaky relu",
                vec![FusedKerSpec::LeakyRelu(s)],
                scalar(|m, a| if a > 0.0 { a } else { m * a }),
            ),
            ("per-row min", vec![FusedKerSpec::PerRowMin(rp)], per_row(min)),
            ("per-row max", vec![FusedKerSpec::PerRowMax(rp)], per_row(max)),
            (
                "per-row add",
                vec![FusedKerSpec::PerRowAdd(rp)],
                per_row(|m, a| m + a),
            ),
            (
                "per-row mul",
                vec![FusedKerSpec::PerRowMul(rp)],
                per_row(|m, a| m * a),
            ),
            (
                "per-row sub",
                vec![FusedKerSpec::PerRowSub(rp)],
                per_row(|m, a| m - a),
            ),
            (
                "per-row sub flipped",
                vec![FusedKerSpec::PerRowSubF(rp)],
                per_row(|m, a| a - m),
            ),
            ("per-col min", vec![FusedKerSpec::PerColMin(cp)], per_col(min)),
            ("per-col max", vec![FusedKerSpec::PerColMax(cp)], per_col(max)),
            (
                "per-col add",
                vec![FusedKerSpec::PerColAdd(cp)],
                per_col(|m, a| m + a),
            ),
            (
                "per-col mul",
                vec![FusedKerSpec::PerColMul(cp)],
                per_col(|m, a| m * a),
            ),
            (
                "per-col sub",
                vec![FusedKerSpec::PerColSub(cp)],
                per_col(|m, a| m - a),
            ),
            (
                "per-col sub flipped",
                vec![FusedKerSpec::PerColSubF(cp)],
                per_col(|m, a| a - m),
            ),
            (
                "q scale",
                vec![FusedKerSpec::QScale(3, RoundingPolicy::Even, 1_234_567)],
                Box::new(move |_, _, acc| acc * qscale),
            ),
            (
                "rounding shift right",
                vec![FusedKerSpec::RoundingShiftRight(3, RoundingPolicy::Even)],
                Box::new(|_, _, acc| acc * 0.125),
            ),
            (
                "shift left",
                vec![FusedKerSpec::ShiftLeft(2)],
                Box::new(|_, _, acc| acc * 4.0),
            ),
            (
                "add unicast, contiguous columns",
                vec![FusedKerSpec::AddUnicast(d_store(&d))],
                Box::new(move |r, c, acc| acc + d2[r * COLS + c]),
            ),
            (
                "add unicast, contiguous rows",
                vec![FusedKerSpec::AddUnicast(d_strided_store)],
                Box::new(move |r, c, acc| acc + ds2[r + c * 3 * ROWS]),
            ),
            (
                "add row-col products",
                vec![FusedKerSpec::AddRowColProducts(rp, cp)],
                Box::new(move |r, c, acc| acc + r2[r] * c2[c]),
            ),
            (
                "relu6 as tract fuses it",
                vec![
                    FusedKerSpec::PerColAdd(cp),
                    FusedKerSpec::ScalarMax(0.0),
                    FusedKerSpec::ScalarMin(6.0),
                ],
                per_col(|m, a| min(6.0, max(0.0, m + a))),
            ),
        ];
        let expected_product = product(k, &a, &b);
        // Columns contiguous (the vector store), rows contiguous (the transposed store), neither.
        for (row_stride, col_stride) in [(COLS, 1), (1, ROWS), (COLS + 3, 1), (1, ROWS + 1), (19, 3)] {
            for (name, ops, reference) in &cases {
                let tile = run(k, &a, &b, ops, row_stride, col_stride);
                for r in 0..ROWS {
                    for c in 0..COLS {
                        let expected = reference(r, c, expected_product[r][c]);
                        assert_eq!(
                            tile[r][c].to_bits(),
                            expected.to_bits(),
                            "{name}, strides {row_stride}/{col_stride}, at ({r}, {c}): {} != {expected}",
                            tile[r][c]
                        );
                    }
                }
            }
        }
    }

    #[wasm_bindgen_test]
    fn empty_products_a_reloaded_tile_and_foreign_stores() {
        // k = 0 leaves the cleared tile; LoadTile reads a row-major tile; a tile of C that is not f32
        // is refused (tract turns the 1 into an error), never written as if it were.
        assert_eq!(run(0, &[], &[], &[], COLS, 1), [[0.0; COLS]; ROWS]);
        let loaded = values(7, ROWS * COLS);
        let tile = run(
            0,
            &[],
            &[],
            &[FusedKerSpec::LoadTile(std::ptr::null(), loaded.as_ptr())],
            COLS,
            1,
        );
        for r in 0..ROWS {
            assert_eq!(tile[r][..], loaded[r * COLS..(r + 1) * COLS]);
        }
        let mut c = vec![0u16; ROWS * COLS];
        let f16_store = OutputStoreKer {
            ptr: c.as_mut_ptr() as *mut u8,
            row_byte_stride: 2 * COLS as isize,
            col_byte_stride: 2,
            item_size: 2,
        };
        let ops = [
            FusedKerSpec::Clear,
            FusedKerSpec::Store(f16_store),
            FusedKerSpec::Done,
        ];
        // SAFETY: `f16_store` points at `c`, a live buffer of the tile's size.
        assert_eq!(unsafe { run_tile(&ops) }, 1);
        assert!(c.iter().all(|&v| v == 0));
    }

    /// How many nodes of `network`'s plan `counts` (from the profile of one run).
    fn nodes(network: &Network, input: &[f32], counts: impl Fn(&NodeTime) -> bool) -> usize {
        let tick = std::cell::Cell::new(0.0);
        let profile = network
            .profile(input, 1, usize::MAX, || {
                tick.set(tick.get() + 1.0);
                tick.get()
            })
            .unwrap();
        profile.slowest.iter().filter(|node| counts(node)).count()
    }

    /// Each model's outputs with `ours` against those with `theirs`, within `1e-5` of each output's scale.
    fn assert_same_outputs(name: &str, ours: &Network, theirs: &Network, input: &[f32]) {
        let (a, b) = (ours.run(input).unwrap(), theirs.run(input).unwrap());
        for (output, (a, b)) in a.iter().zip(&b).enumerate() {
            let scale = b.iter().fold(1e-6_f32, |m, v| m.max(v.abs()));
            let diff = super::reference::max_abs_diff(a, b);
            assert!(
                diff <= 1e-5 * scale,
                "{name} output {output}: max diff {diff} (scale {scale})"
            );
        }
    }

    /// tract's products (our 1x1 op off, to have every product tract's) with our kernel and with tract's.
    #[wasm_bindgen_test]
    fn the_three_models_give_tracts_own_outputs_with_our_kernel() {
        let ours_in = |node: &NodeTime| node.detail.contains(KERNEL_NAME);
        let (ours, theirs) = (Models::load(Kernels::GEMM), Models::load(Kernels::TRACTS));
        for ((name, ours, shape), (_, theirs, _)) in ours.networks().into_iter().zip(theirs.networks()) {
            let input = values(8, shape.iter().product());
            assert!(
                nodes(ours, &input, ours_in) > 10,
                "{name}: our kernel is not in the plan"
            );
            assert_eq!(
                nodes(theirs, &input, ours_in),
                0,
                "{name}: tract's plan should not use our kernel"
            );
            assert_same_outputs(name, ours, theirs, &input);
        }
    }

    /// The worker's models (our 1x1 op, in both layouts, and our kernel) against tract's own.
    #[wasm_bindgen_test]
    fn the_three_models_give_tracts_own_outputs_with_our_1x1_op() {
        let pointwise = |node: &NodeTime| node.kind == pointwise::OP_NAME;
        let (ours, theirs) = (Models::load(Kernels::OURS), Models::load(Kernels::TRACTS));
        for ((name, ours, shape), (_, theirs, _)) in ours.networks().into_iter().zip(theirs.networks()) {
            let input = values(9, shape.iter().product());
            assert!(
                nodes(ours, &input, pointwise) > 30,
                "{name}: our 1x1 op is not in the plan"
            );
            assert_eq!(
                nodes(theirs, &input, pointwise),
                0,
                "{name}: tract's plan should not use our op"
            );
            assert_same_outputs(name, ours, theirs, &input);
        }
    }
}
