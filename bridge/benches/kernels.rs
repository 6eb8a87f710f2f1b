//! Our convolution kernels alone, on the person detector's (SSDLite-MobileNetV2, 300x300) shapes in the
//! layouts its plan runs them (and two channels-first for comparison), on every ISA this CPU has and in the
//! portable code: `cargo bench -p cobotsense-bridge --bench kernels`.
//! The ISAs' runs alternate (one run of each in turn, 40 rounds), so that a slow spell of the machine
//! lands on all of them; prints each one's median (ms) and its ratio to AVX2. Before each run a 4 MB
//! buffer is swept, so that the run's input and output come from the L3 cache, not L1/L2, as in a plan
//! where the layer before has just written 1-9 MB (the whole models' figures: `--bench models`).
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "tests, benches and the fuzzer: a panic is a failed run with its message"
)]

use std::hint::black_box;
use std::time::Instant;

use cobotsense_core::models::depthwise::{Clip, Depthwise, Geometry, Layout};
use cobotsense_core::models::image_conv::ImageConv;
use cobotsense_core::models::isa::{self, Isa};

const ROUNDS: usize = 40;
const RELU6: Clip = Clip { lo: 0.0, hi: 6.0 };

/// `n` repeatable values in [-1, 1).
fn values(n: usize, seed: usize) -> Vec<f32> {
    (0..n)
        .map(|i| ((i * 7919 + seed * 104_729) % 2000) as f32 / 1000.0 - 1.0)
        .collect()
}

/// One run of a kernel made for an ISA (`None`: the portable code).
type Run = (Option<Isa>, Box<dyn FnMut()>);

/// One kernel on each ISA: a name and a run per ISA.
struct Case {
    name: String,
    runs: Vec<Run>,
}

/// A run of `made` on each ISA here (`on_isa`), from `input` into an output of `output_len`.
fn runs_on_each_isa<K: Clone + 'static>(
    made: &K,
    on_isa: fn(K, Option<Isa>) -> Option<K>,
    run: fn(&K, &[f32], &mut [f32]) -> Option<()>,
    input: &[f32],
    output_len: usize,
) -> Vec<Run> {
    isa::here()
        .map(|on| {
            let op = on_isa(made.clone(), on).unwrap();
            let (input, mut output) = (input.to_vec(), vec![0.0; output_len]);
            let run: Box<dyn FnMut()> = Box::new(move || run(&op, black_box(&input), &mut output).unwrap());
            (on, run)
        })
        .collect()
}

fn depthwise(layout: Layout, channels: usize, size: usize, stride: usize, pad: [usize; 2]) -> Case {
    let geometry = Geometry::new(
        layout,
        channels,
        [size, size],
        [3, 3],
        [stride, stride],
        [pad[0], pad[0]],
        [pad[1], pad[1]],
    )
    .unwrap();
    let kernel = values(channels * 9, 1);
    let bias = values(channels, 2);
    let made = Depthwise::new(geometry.clone(), &kernel, &bias, RELU6).unwrap();
    let input = values(geometry.input_len(), 3);
    let runs = runs_on_each_isa(
        &made,
        Depthwise::on_isa,
        Depthwise::run,
        &input,
        geometry.output_len(),
    );
    Case {
        name: format!("depthwise 3x3 {layout:?} {channels} x {size}x{size} stride {stride}"),
        runs,
    }
}

fn image_conv() -> Case {
    let geometry = Geometry::new(
        Layout::ChannelsLast,
        3,
        [300, 300],
        [3, 3],
        [2, 2],
        [0, 0],
        [1, 1],
    )
    .unwrap();
    let made = ImageConv::new(geometry.clone(), 32, &values(32 * 27, 4), &values(32, 5), RELU6).unwrap();
    let input = values(geometry.input_len(), 6);
    let runs = runs_on_each_isa(
        &made,
        ImageConv::on_isa,
        ImageConv::run,
        &input,
        made.output_len(),
    );
    Case {
        name: "image conv 3x3 3 -> 32 x 300x300 stride 2".to_owned(),
        runs,
    }
}

fn main() {
    let cases = [
        image_conv(),
        depthwise(Layout::ChannelsLast, 32, 150, 1, [1, 1]),
        // The blocks' (models::channels_last): channels-last in the plans, channels-first for comparison.
        depthwise(Layout::ChannelsLast, 96, 150, 2, [0, 1]),
        depthwise(Layout::ChannelsFirst, 96, 150, 2, [0, 1]),
        depthwise(Layout::ChannelsFirst, 144, 75, 1, [1, 1]),
        depthwise(Layout::ChannelsLast, 144, 75, 2, [1, 1]),
        depthwise(Layout::ChannelsLast, 192, 38, 1, [1, 1]),
        depthwise(Layout::ChannelsLast, 576, 19, 1, [1, 1]),
        depthwise(Layout::ChannelsFirst, 576, 19, 1, [1, 1]),
        depthwise(Layout::ChannelsLast, 960, 10, 1, [1, 1]),
    ];
    let mut sweep = vec![0u8; 4 << 20];
    println!(
        "each ISA's median of {ROUNDS} alternating runs (ms), caches swept between runs; ratio to AVX2 in brackets"
    );
    for mut case in cases {
        let mut ms = vec![Vec::with_capacity(ROUNDS); case.runs.len()];
        for round in 0..ROUNDS + 2 {
            for (times, (_, run)) in ms.iter_mut().zip(&mut case.runs) {
                for line in sweep.iter_mut().step_by(64) {
                    *line = line.wrapping_add(1);
                }
                black_box(&mut sweep);
                let started = Instant::now();
                run();
                // The first two rounds warm up.
                if round >= 2 {
                    times.push(started.elapsed().as_secs_f64() * 1e3);
                }
            }
        }
        let medians: Vec<f64> = ms
            .iter_mut()
            .map(|times| {
                times.sort_by(f64::total_cmp);
                times[times.len() / 2]
            })
            .collect();
        let avx2 = case
            .runs
            .iter()
            .position(|(isa, _)| isa::describe(*isa) == "Avx2")
            .map(|at| medians[at]);
        let line: Vec<String> = case
            .runs
            .iter()
            .zip(&medians)
            .map(|((isa, _), &median)| {
                let ratio = avx2.map_or_else(String::new, |base| format!(" ({:.2})", median / base));
                format!("{} {median:.3}{ratio}", isa::describe(*isa))
            })
            .collect();
        println!("{:52} {}", case.name, line.join("  "));
    }
}
