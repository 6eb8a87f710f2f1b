//! Inference time of the three models in tract, natively, one thread, on fixed input tensors:
//! `cargo bench -p cobotsense-bridge --bench models`; `scripts/bench_models.sh` times onnxruntime (PyPI,
//! one thread) on the same tensors and prints the ratio. Inputs: the classifier gets the onnxruntime
//! reference tensor of `skimage_astronaut` (`refs/models/*.cls_in.npy`); the detectors get that photo
//! through our Pillow-exact preprocessing, written to `$CARGO_TARGET_DIR/bench-models/` for the other side.
//! Prints medians and p95 over 30 runs (after 3 warm-up runs), then one JSON line. The detectors' figures
//! include their decoding and NMS; the preprocessing (not in the figures) is timed on its own.
//! `COBOTSENSE_BENCH_OPS=tract` runs the models with tract's own convolutions instead of ours (the
//! `use_ours(false)` switches), for the before/after comparison in BENCHMARKS.md;
//! `COBOTSENSE_BENCH_ISA=avx2` keeps our kernels on AVX2 where the CPU has AVX-512.
//! `COBOTSENSE_BENCH_SERVE=1`: after the JSON line, runs model `i` once per stdin line `run i` and
//! answers `ms <time>` (`scripts/bench_models.sh`'s paired runs against onnxruntime); ends at end of input.
//! `COBOTSENSE_BENCH_AB=channels-last`: then each model also loaded without the channels-last blocks
//! (`models::channels_last`), the two run alternately in this process (40 pairs): their medians and ratio.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::let_underscore_must_use,
    reason = "tests, benches and the fuzzer: a panic is a failed run with its message; results they drop are not under test"
)]

use std::hint::black_box;
use std::io::{BufRead, Write};
use std::path::{Path, PathBuf};
use std::time::Instant;

use cobotsense_core::models::card::LabelSource;
use cobotsense_core::models::network::Network;
use cobotsense_core::models::tensor::ModelInput;
use cobotsense_core::models::{Detector, ImageClassifier, Labels, ModelCard, Pick, Profile};
use cobotsense_core::vision::{PackedFrame, PixelFormat};

const RUNS: usize = 30;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn load(stem: &str) -> (ModelCard, Vec<u8>, Labels, PathBuf) {
    let dir = root().join("public/models");
    let card =
        ModelCard::from_json(&std::fs::read_to_string(dir.join(format!("{stem}.json"))).unwrap()).unwrap();
    let text = match &card.labels {
        LabelSource::File(f) => Some(std::fs::read_to_string(dir.join(f)).unwrap()),
        LabelSource::Inline(_) => None,
    };
    let labels = Labels::from_source(&card.labels, text.as_deref()).unwrap();
    let onnx_path = dir.join(&card.file);
    let onnx = std::fs::read(&onnx_path).expect("run scripts/models.sh first");
    (card, onnx, labels, onnx_path)
}

fn npy_f32(path: &Path) -> Vec<f32> {
    let bytes = std::fs::read(path).unwrap();
    let header = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
    bytes[10 + header..]
        .chunks_exact(4)
        .map(|b| f32::from_le_bytes(b.try_into().unwrap()))
        .collect()
}

#[path = "../../tests/support/testdata.rs"]
mod testdata;
#[path = "common/timing.rs"]
mod timing;

fn timed(run: impl FnMut()) -> (f64, f64) {
    timing::median_p95_ms(RUNS, 3, run)
}

/// Where tract's time goes: each node timed over 10 runs, summed per operator kind (top 8 printed), and
/// the 8 slowest nodes with what tract says of them (a product's m, k, n and kernel).
fn profile(name: &str, network: &Network, tensor: &[f32], median_ms: f64) {
    let clock = Instant::now();
    let Profile { kinds, slowest } = network
        .profile(tensor, 10, 8, || clock.elapsed().as_secs_f64() * 1e3)
        .unwrap();
    let total: f64 = kinds.iter().map(|k| k.ms_per_run).sum();
    println!("{name}: nodes sum to {total:.1} ms per run (the whole run: {median_ms:.1} ms)");
    for kind in kinds.iter().take(8) {
        println!(
            "  {:28} {:3} nodes {:6.2} ms {:5.1} %",
            kind.kind,
            kind.nodes,
            kind.ms_per_run,
            100.0 * kind.ms_per_run / total
        );
    }
    println!("  slowest nodes:");
    for node in &slowest {
        println!(
            "  {:6.2} ms {:14} {}",
            node.ms_per_run,
            node.kind,
            node_detail(&node.detail)
        );
    }
}

/// The part of a node's description that says what it computes: for a product `Mult: m:.. k:.. n:.. with
/// [kernel]`, else the description cut to 100 characters.
fn node_detail(detail: &str) -> &str {
    let part = detail.find("Mult: ").map_or(detail, |at| &detail[at..]);
    let end = part.find("; Ops").unwrap_or(part.len()).min(100);
    &part[..part.floor_char_boundary(end)]
}

/// The widest ISA our kernels may use: `COBOTSENSE_BENCH_ISA=avx2` or `avx512` (the default:
/// the widest the CPU has); which one it got, for the first line of the output.
#[cfg(target_arch = "x86_64")]
fn choose_isa() -> String {
    use cobotsense_core::models::isa::{Isa, use_widest};
    let widest = match std::env::var("COBOTSENSE_BENCH_ISA").as_deref() {
        Ok("avx512") | Err(std::env::VarError::NotPresent) => None,
        Ok("avx2") => Some(Isa::Avx2),
        Ok(other) => panic!("COBOTSENSE_BENCH_ISA={other}: say `avx512` or `avx2`"),
        Err(e) => panic!("COBOTSENSE_BENCH_ISA: {e}"),
    };
    use_widest(widest);
    Isa::best().map_or_else(|| " (no ISA: tract's)".to_owned(), |isa| format!(" on {isa:?}"))
}

/// Which convolution ops the models run with: ours (the default) or, with `COBOTSENSE_BENCH_OPS=tract`,
/// tract's own; said on the first line of the output.
fn choose_ops() {
    let tract_ops = match std::env::var("COBOTSENSE_BENCH_OPS").as_deref() {
        Ok("tract") => true,
        Ok("ours") | Err(std::env::VarError::NotPresent) => false,
        Ok(other) => panic!("COBOTSENSE_BENCH_OPS={other}: say `ours` or `tract`"),
        Err(e) => panic!("COBOTSENSE_BENCH_OPS: {e}"),
    };
    cobotsense_core::models::depthwise::use_ours(!tract_ops);
    cobotsense_core::models::image_conv::use_ours(!tract_ops);
    #[cfg(target_arch = "x86_64")]
    cobotsense_core::models::pointwise::use_ours(!tract_ops);
    #[cfg(target_arch = "x86_64")]
    let isa = choose_isa();
    #[cfg(not(target_arch = "x86_64"))]
    let isa = "";
    let ops = if tract_ops {
        "tract's own".to_owned()
    } else {
        format!("ours (depthwise, 1x1, image){isa}")
    };
    println!("convolution ops: {ops}");
}

fn main() {
    choose_ops();
    let out = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root().join("target"))
        .join("bench-models");
    std::fs::create_dir_all(&out).unwrap();
    let photo = testdata::path("images/skimage_astronaut.png");
    let rgb = image::open(&photo).unwrap().to_rgb8();
    let frame = PackedFrame::new(
        rgb.width() as usize,
        rgb.height() as usize,
        PixelFormat::Rgb,
        rgb.as_raw(),
    )
    .unwrap();
    let mut results = Vec::new();
    // One run of each model, for the paired runs (`serve`).
    let mut runners: Vec<Box<dyn FnMut()>> = Vec::new();

    let (card, onnx, labels, path) = load("efficientnet_lite0");
    let classifier = ImageClassifier::new(&card, &onnx, labels).unwrap();
    let tensor = npy_f32(&testdata::path("refs/models/skimage_astronaut.cls_in.npy"));
    let (median, p95) = timed(|| {
        black_box(classifier.scores(black_box(&tensor)).unwrap());
    });
    profile(&card.name, classifier.network(), &tensor, median);
    let input = out.join("efficientnet_lite0.f32");
    std::fs::write(
        &input,
        tensor.iter().flat_map(|v| v.to_le_bytes()).collect::<Vec<u8>>(),
    )
    .unwrap();
    results.push((card, path, input, median, p95));
    runners.push(Box::new(move || {
        black_box(classifier.scores(black_box(&tensor)).unwrap());
    }));

    for stem in ["person_ssdlite_mbv2", "ssd_mbv2_oidv4"] {
        let (card, onnx, labels, path) = load(stem);
        let detector = Detector::new(&card, &onnx, labels).unwrap();
        let mut input = ModelInput::default();
        let tensor = input.prepare(&frame, &card.input).to_vec();
        let (prepare_ms, _) = timed(|| {
            black_box(input.prepare(black_box(&frame), &card.input));
        });
        println!(
            "{}: the photo's resize + normalisation to the input tensor {prepare_ms:.2} ms",
            card.name
        );
        let (median, p95) = timed(|| {
            black_box(
                detector
                    .detect_tensor(black_box(&tensor), (512, 512), Pick::BestClass, 0.5)
                    .unwrap(),
            );
        });
        profile(&card.name, detector.network(), &tensor, median);
        let input = out.join(format!("{stem}.f32"));
        std::fs::write(
            &input,
            tensor.iter().flat_map(|v| v.to_le_bytes()).collect::<Vec<u8>>(),
        )
        .unwrap();
        results.push((card, path, input, median, p95));
        runners.push(Box::new(move || {
            black_box(
                detector
                    .detect_tensor(black_box(&tensor), (512, 512), Pick::BestClass, 0.5)
                    .unwrap(),
            );
        }));
    }

    for (card, _, _, median, p95) in &results {
        println!("{:48} {median:7.1} ms (p95 {p95:.1})", card.name);
    }
    let json: Vec<serde_json::Value> = results
        .iter()
        .map(|(card, path, input, median, p95)| {
            serde_json::json!({
                "name": card.name, "onnx": path, "input_name": card.input.name, "input": input,
                "shape": card.input.shape(), "median_ms": median, "p95_ms": p95,
            })
        })
        .collect();
    println!("{}", serde_json::Value::Array(json));
    match std::env::var("COBOTSENSE_BENCH_AB").as_deref() {
        #[cfg(target_arch = "x86_64")]
        Ok("channels-last") => compare_without_channels_last(&mut runners, &results, &frame),
        Ok(other) => panic!("COBOTSENSE_BENCH_AB={other}: say `channels-last`"),
        Err(_) => {}
    }
    if std::env::var_os("COBOTSENSE_BENCH_SERVE").is_some() {
        serve(&mut runners);
    }
}

/// The models as loaded (`runners`) against the same models loaded without the channels-last blocks, one
/// run of each in turn, 40 pairs after 3: each one's median and the ratio of the medians.
#[cfg(target_arch = "x86_64")]
fn compare_without_channels_last<T>(
    runners: &mut [Box<dyn FnMut()>],
    results: &[(ModelCard, T, T, f64, f64)],
    frame: &PackedFrame,
) {
    cobotsense_core::models::channels_last::use_ours(false);
    let mut without = Vec::new();
    for (card, ..) in results {
        let stem = card.file.trim_end_matches(".onnx");
        let (card, onnx, labels, _) = load(stem);
        let run: Box<dyn FnMut()> = match card.task() {
            cobotsense_core::models::Task::Classify => {
                let classifier = ImageClassifier::new(&card, &onnx, labels).unwrap();
                let tensor = npy_f32(&testdata::path("refs/models/skimage_astronaut.cls_in.npy"));
                Box::new(move || {
                    black_box(classifier.scores(black_box(&tensor)).unwrap());
                })
            }
            _ => {
                let detector = Detector::new(&card, &onnx, labels).unwrap();
                let tensor = ModelInput::default().prepare(frame, &card.input).to_vec();
                Box::new(move || {
                    black_box(
                        detector
                            .detect_tensor(black_box(&tensor), (512, 512), Pick::BestClass, 0.5)
                            .unwrap(),
                    );
                })
            }
        };
        without.push(run);
    }
    cobotsense_core::models::channels_last::use_ours(true);
    println!("with / without the channels-last blocks, alternating in this process (40 pairs), ms");
    for (((card, ..), with), without) in results.iter().zip(runners).zip(&mut without) {
        let mut ms = [Vec::new(), Vec::new()];
        for pair in 0..43 {
            for (times, run) in ms.iter_mut().zip([&mut *with, &mut *without]) {
                let started = Instant::now();
                run();
                if pair >= 3 {
                    times.push(started.elapsed().as_secs_f64() * 1e3);
                }
            }
        }
        let [with_ms, without_ms] = ms.map(|mut times| {
            times.sort_by(f64::total_cmp);
            times[times.len() / 2]
        });
        println!(
            "{:48} {with_ms:7.2} {without_ms:7.2} {:6.3}",
            card.name,
            with_ms / without_ms
        );
    }
}

/// Runs model `i` once per stdin line `run i`, answering `ms <time>` on stdout, until the input ends.
fn serve(runners: &mut [Box<dyn FnMut()>]) {
    let mut stdout = std::io::stdout().lock();
    for line in std::io::stdin().lock().lines() {
        let line = line.unwrap();
        let index: usize = line
            .strip_prefix("run ")
            .and_then(|i| i.trim().parse().ok())
            .unwrap_or_else(|| panic!("serve: `{line}`: say `run <model index>`"));
        let runner = runners
            .get_mut(index)
            .unwrap_or_else(|| panic!("serve: no model {index}"));
        let started = Instant::now();
        runner();
        writeln!(stdout, "ms {}", started.elapsed().as_secs_f64() * 1e3).unwrap();
        stdout.flush().unwrap();
    }
}
