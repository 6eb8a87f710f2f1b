//! Our 1x1 convolution (`models::pointwise`: x86-64 with AVX2 + FMA natively, SIMD128 in wasm32) against
//! the definition: `out[o][p] = clip(bias[o] + sum_i weight[o][i] * x[i][p])`, summed in f64, with the
//! input and the output each channels-first or channels-last. Any channel counts (whole tiles and not)
//! and pixel counts (whole panels and not, several cache chunks). Natively `cargo test --test
//! pointwise` (and any sizes with proptest); in headless Chromium `cargo test --release --target
//! wasm32-unknown-unknown --test pointwise` (scripts/test.sh).
#![cfg(any(
    target_arch = "x86_64",
    all(target_arch = "wasm32", target_feature = "simd128")
))]
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "tests: a panic is a failed run with its message"
)]

use cobotsense_core::models::depthwise::Clip;
use cobotsense_core::models::isa::Isa;
use cobotsense_core::models::pointwise::{Layout, Layouts, Pointwise, PointwiseError};
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

#[path = "common/kernel_checks.rs"]
mod kernel_checks;
use kernel_checks::{values, within_rounding};

#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

/// Every pair of input and output layouts.
fn every_layouts() -> Vec<Layouts> {
    let each = [Layout::ChannelsFirst, Layout::ChannelsLast];
    each.iter()
        .flat_map(|&input| each.map(|output| Layouts { input, output }))
        .collect()
}

/// Where channel `channel` of pixel `pixel` lies in a `[channels][pixels]` or `[pixels][channels]` array.
fn at(layout: Layout, channel: usize, pixel: usize, channels: usize, pixels: usize) -> usize {
    match layout {
        Layout::ChannelsFirst => channel * pixels + pixel,
        Layout::ChannelsLast => pixel * channels + channel,
    }
}

/// The ISAs this CPU has (natively AVX2 + FMA at least, AVX-512F where it has it): each is checked.
fn isas_here() -> Vec<Isa> {
    // The 1x1 convolution has no portable code (tract's product runs there).
    let here: Vec<Isa> = kernel_checks::isas_here().flatten().collect();
    assert!(
        !here.is_empty(),
        "this CPU lacks the kernel's instructions (natively AVX2 + FMA): it cannot be tested here"
    );
    here
}

fn check(inputs: usize, outputs: usize, pixels: usize, clip: Clip, seed: u64, layouts: Layouts) {
    for isa in isas_here() {
        check_on(isa, (inputs, outputs, pixels), clip, seed, layouts);
    }
}

fn check_on(
    isa: Isa,
    (inputs, outputs, pixels): (usize, usize, usize),
    clip: Clip,
    seed: u64,
    layouts: Layouts,
) {
    let (x, weights, bias) = (
        values(inputs * pixels, seed),
        values(inputs * outputs, seed + 1),
        values(outputs, seed + 2),
    );
    let pointwise = Pointwise::with_isa(inputs, outputs, &weights, &bias, clip, layouts, isa).unwrap();
    let mut ours = vec![f32::NAN; outputs * pixels];
    pointwise.run(&x, &mut ours).expect("the lengths fit");
    for o in 0..outputs {
        for p in 0..pixels {
            let sum = (0..inputs).fold(f64::from(bias[o]), |sum, i| {
                let input = x[at(layouts.input, i, p, inputs, pixels)];
                sum + f64::from(weights[o * inputs + i]) * f64::from(input)
            });
            let expected = (sum as f32).max(clip.lo).min(clip.hi);
            let got = ours[at(layouts.output, o, p, outputs, pixels)];
            assert!(
                within_rounding(got, expected, (inputs as f32).sqrt()),
                "{isa:?}, {inputs} -> {outputs} x {pixels}, {layouts:?}: out[{o}][{p}] ours {got}, definition {expected}"
            );
        }
    }
}

/// The models' shapes: few input channels on large planes, many on small ones; in every layout.
#[test]
fn the_models_shapes_match_the_definition() {
    let relu6 = Clip { lo: 0.0, hi: 6.0 };
    for (seed, &(inputs, outputs, pixels)) in [
        (16, 96, 12544),
        (24, 144, 5625),
        (1280, 256, 100),
        (320, 1280, 49),
        (1152, 320, 49),
        (96, 24, 361),
        (512, 24, 9),
    ]
    .iter()
    .enumerate()
    {
        for layouts in every_layouts() {
            check(inputs, outputs, pixels, relu6, seed as u64, layouts);
        }
    }
}

/// Every small size (part tiles and part panels on both sides), each layout, each kind of clip.
#[test]
fn small_sizes_match_the_definition() {
    let clips = [Clip::NONE, Clip { lo: 0.0, hi: 6.0 }, Clip { lo: -0.5, hi: 0.25 }];
    let mut seed = 0;
    for inputs in [1, 2, 5, 8, 13] {
        for outputs in [1, 3, 4, 6, 7, 12, 13, 33] {
            for pixels in [1, 7, 8, 9, 16, 17, 32, 33] {
                for layouts in every_layouts() {
                    seed += 3;
                    check(inputs, outputs, pixels, clips[seed as usize % 3], seed, layouts);
                }
            }
        }
    }
}

/// A 1x1 convolution runs on the widest ISA the CPU has; `use_widest` caps it (and only for ops made
/// after the call).
#[test]
fn the_widest_isa_here_is_chosen() {
    let here = isas_here();
    let made = || {
        Pointwise::new(2, 3, &[0.5; 6], &[0.0; 3], Clip::NONE)
            .unwrap()
            .isa()
    };
    assert_eq!(Isa::best(), Some(here[0]));
    assert_eq!(made(), here[0]);
    #[cfg(target_arch = "x86_64")]
    {
        assert_eq!(
            Isa::Avx512.supported(),
            std::is_x86_feature_detected!("avx512f"),
            "AVX-512F asked of the CPU"
        );
        cobotsense_core::models::isa::use_widest(Some(Isa::Avx2));
        let capped = made();
        cobotsense_core::models::isa::use_widest(None);
        assert_eq!(capped, Isa::Avx2);
        assert_eq!(made(), here[0]);
    }
}

#[test]
fn bad_sizes_are_errors_not_panics() {
    assert_eq!(
        Pointwise::new(0, 3, &[], &[0.0; 3], Clip::NONE),
        Err(PointwiseError::Empty)
    );
    assert!(matches!(
        Pointwise::new(2, 3, &[0.0; 5], &[0.0; 3], Clip::NONE),
        Err(PointwiseError::Weights { .. })
    ));
    assert!(matches!(
        Pointwise::new(2, 3, &[0.0; 6], &[0.0; 2], Clip::NONE),
        Err(PointwiseError::Bias { .. })
    ));
    let pointwise = Pointwise::new(2, 3, &[0.0; 6], &[0.0; 3], Clip::NONE).unwrap();
    let mut out = vec![0.0; 12];
    assert_eq!(pointwise.run(&[0.0; 7], &mut out), None);
    assert_eq!(pointwise.run(&[0.0; 8], &mut out), Some(()));
}

#[cfg(not(target_arch = "wasm32"))]
mod any_sizes {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(200))]
        #[test]
        fn any_sizes_match_the_definition(
            inputs in 1usize..80,
            outputs in 1usize..40,
            pixels in 1usize..200,
            clip in prop_oneof![Just(Clip::NONE), Just(Clip { lo: 0.0, hi: 6.0 }), Just(Clip { lo: -0.5, hi: 0.25 })],
            seed in any::<u64>(),
            layouts in proptest::sample::select(every_layouts()),
        ) {
            check(inputs, outputs, pixels, clip, seed, layouts);
        }
    }
}

/// A 1x1 convolution moved to other layouts (`in_layouts`, as the channels-last blocks do) computes what
/// one made for them does, on every ISA here.
#[test]
fn moved_to_other_layouts_it_computes_the_same() {
    let (inputs, outputs, pixels) = (19, 37, 45);
    let weights = values(inputs * outputs, 7);
    let bias = values(outputs, 8);
    let relu6 = Clip { lo: 0.0, hi: 6.0 };
    let x = values(inputs * pixels, 9);
    let all = [Layout::ChannelsFirst, Layout::ChannelsLast];
    for isa in isas_here() {
        let first = Pointwise::with_isa(
            inputs,
            outputs,
            &weights,
            &bias,
            relu6,
            Layouts::CHANNELS_FIRST,
            isa,
        )
        .unwrap();
        for (input, output) in all.iter().flat_map(|&i| all.iter().map(move |&o| (i, o))) {
            let layouts = Layouts { input, output };
            let made = Pointwise::with_isa(inputs, outputs, &weights, &bias, relu6, layouts, isa).unwrap();
            let moved = first.in_layouts(layouts).unwrap();
            assert_eq!(moved, made, "{isa:?} {layouts:?}");
            let (mut a, mut b) = (vec![0.0; outputs * pixels], vec![1.0; outputs * pixels]);
            moved.run(&x, &mut a).unwrap();
            made.run(&x, &mut b).unwrap();
            assert_eq!(a, b, "{isa:?} {layouts:?}");
        }
    }
}
