//! Our convolution over an image's few channels (`models::image_conv::kernel`, channels last) against the
//! definition: `out[y][x][o] = clip(bias[o] + sum over (a, b, i) of kernel[o][i][a][b] x in[y*s + a - pad]
//! [x*s + b - pad][i])`, zero outside the input, summed in f64. Any sizes, strides, paddings and channel
//! counts, and the models' stem (3x3 stride 2, 3 -> 32 channels).
#![cfg(not(target_arch = "wasm32"))]
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "tests: a panic is a failed run with its message"
)]

use cobotsense_core::models::depthwise::{Clip, Geometry, GeometryError, Layout, WeightsError};
use cobotsense_core::models::image_conv::ImageConv;
use proptest::prelude::*;

#[path = "common/kernel_checks.rs"]
mod kernel_checks;
use cobotsense_core::models::isa::Isa;
use kernel_checks::{isas_here, source, values, within_rounding};

/// Checks the geometry on every ISA this CPU has and in the portable code.
fn check(geometry: Geometry, outputs: usize, clip: Clip, seed: u64) {
    let (inputs, [kh, kw]) = (geometry.channels, geometry.kernel_hw);
    let input = values(geometry.input_len(), seed);
    let kernel = values(outputs * inputs * kh * kw, seed + 1);
    let bias = values(outputs, seed + 2);
    let made = ImageConv::new(geometry.clone(), outputs, &kernel, &bias, clip).unwrap();
    for isa in isas_here() {
        let conv = made.clone().on_isa(isa).expect("an ISA this CPU has");
        let mut ours = vec![f32::NAN; conv.output_len()];
        conv.run(&input, &mut ours).expect("the lengths fit");
        compare(&geometry, outputs, clip, [&input, &kernel, &bias], &ours, isa);
    }
}

/// `ours` against the definition on `input`, `kernel`, `bias`.
fn compare(
    geometry: &Geometry,
    outputs: usize,
    clip: Clip,
    [input, kernel, bias]: [&[f32]; 3],
    ours: &[f32],
    isa: Option<Isa>,
) {
    let (inputs, [h, w], [kh, kw], [sh, sw], [pt, pl], [oh, ow]) = (
        geometry.channels,
        geometry.input_hw,
        geometry.kernel_hw,
        geometry.stride_hw,
        geometry.pad_before_hw,
        geometry.output_hw,
    );
    for y in 0..oh {
        for x in 0..ow {
            for o in 0..outputs {
                let mut sum = f64::from(bias[o]);
                for a in 0..kh {
                    for b in 0..kw {
                        let (Some(iy), Some(ix)) = (source(y, a, sh, pt, h), source(x, b, sw, pl, w)) else {
                            continue;
                        };
                        for i in 0..inputs {
                            let value = input[(iy * w + ix) * inputs + i];
                            sum += f64::from(kernel[((o * inputs + i) * kh + a) * kw + b]) * f64::from(value);
                        }
                    }
                }
                let expected = (sum as f32).max(clip.lo).min(clip.hi);
                let got = ours[(y * ow + x) * outputs + o];
                assert!(
                    within_rounding(got, expected, 1.0),
                    "{isa:?}: out[{y}][{x}][{o}] ours {got}, definition {expected} ({geometry:?})"
                );
            }
        }
    }
}

#[test]
fn the_models_stem_matches_the_definition() {
    let relu6 = Clip { lo: 0.0, hi: 6.0 };
    let stem = Geometry::new(
        Layout::ChannelsLast,
        3,
        [300, 300],
        [3, 3],
        [2, 2],
        [0, 0],
        [1, 1],
    )
    .unwrap();
    check(stem, 32, relu6, 1);
    let efficientnet = Geometry::new(
        Layout::ChannelsLast,
        3,
        [224, 224],
        [3, 3],
        [2, 2],
        [0, 0],
        [1, 1],
    )
    .unwrap();
    check(efficientnet, 32, relu6, 2);
}

#[test]
fn channels_first_or_wrong_weights_are_errors() {
    let first = Geometry::new(Layout::ChannelsFirst, 3, [8, 8], [3, 3], [1, 1], [1, 1], [1, 1]).unwrap();
    assert_eq!(
        ImageConv::new(first, 4, &[0.0; 108], &[0.0; 4], Clip::NONE),
        Err(WeightsError::Layout {
            expected: Layout::ChannelsLast
        })
    );
    let last = Geometry::new(Layout::ChannelsLast, 3, [8, 8], [3, 3], [1, 1], [1, 1], [1, 1]).unwrap();
    assert!(ImageConv::new(last.clone(), 4, &[0.0; 107], &[0.0; 4], Clip::NONE).is_err());
    assert!(ImageConv::new(last.clone(), 4, &[0.0; 108], &[0.0; 3], Clip::NONE).is_err());
    let conv = ImageConv::new(last, 4, &[0.0; 108], &[0.0; 4], Clip::NONE).unwrap();
    let mut out = vec![0.0; conv.output_len()];
    assert_eq!(conv.run(&[0.0; 191], &mut out), None);
    assert_eq!(conv.run(&[0.0; 192], &mut out), Some(()));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]
    #[test]
    fn any_geometry_matches_the_definition(
        inputs in 1usize..5,
        outputs in 1usize..70,
        h in 1usize..16,
        w in 1usize..16,
        k in 1usize..6,
        s in 1usize..4,
        pads in proptest::array::uniform4(0usize..3),
        clip in prop_oneof![Just(Clip::NONE), Just(Clip { lo: 0.0, hi: 6.0 })],
        seed in any::<u64>(),
    ) {
        match Geometry::new(Layout::ChannelsLast, inputs, [h, w], [k, k], [s, s], [pads[0], pads[1]], [pads[2], pads[3]]) {
            Ok(geometry) => check(geometry, outputs, clip, seed),
            Err(GeometryError::KernelLargerThanInput { .. }) => prop_assert!(k > h + pads[0] + pads[2] || k > w + pads[1] + pads[3]),
            Err(error) => prop_assert!(false, "{error}"),
        }
    }
}
