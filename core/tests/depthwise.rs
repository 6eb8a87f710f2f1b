//! Our depthwise convolution (`models::depthwise::kernel`) against the definition: every output the bias
//! plus the sum over the kernel of weight x input at `out * stride + tap - pad` (zero outside the
//! input), summed in f64, then clipped. Any sizes, strides, paddings and both layouts, including the
//! 7x7-plane / 5x5-kernel shapes where the border is most of the plane.
#![cfg(not(target_arch = "wasm32"))]
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "tests: a panic is a failed run with its message"
)]

use cobotsense_core::models::depthwise::{Clip, Depthwise, Geometry, GeometryError, Layout};
use proptest::prelude::*;

#[path = "common/kernel_checks.rs"]
mod kernel_checks;
use kernel_checks::{isas_here, source, values, within_rounding};

struct Case {
    geometry: Geometry,
    images: usize,
    input: Vec<f32>,
    kernel: Vec<f32>,
    bias: Vec<f32>,
    clip: Clip,
}

/// The definition, on `[images][C][H][W]` or `[images][H][W][C]` as the layout says.
fn reference(case: &Case) -> Vec<f32> {
    let g = &case.geometry;
    let (c_n, [h, w], [kh, kw], [sh, sw], [pt, pl], [oh, ow]) = (
        g.channels,
        g.input_hw,
        g.kernel_hw,
        g.stride_hw,
        g.pad_before_hw,
        g.output_hw,
    );
    let at = |image: usize, c: usize, y: usize, x: usize, [rows, cols]: [usize; 2]| match g.layout {
        Layout::ChannelsFirst => ((image * c_n + c) * rows + y) * cols + x,
        Layout::ChannelsLast => ((image * rows + y) * cols + x) * c_n + c,
    };
    let mut out = vec![0.0; case.images * g.output_len()];
    for image in 0..case.images {
        for c in 0..c_n {
            for y in 0..oh {
                for x in 0..ow {
                    let mut sum = f64::from(case.bias[c]);
                    for a in 0..kh {
                        for b in 0..kw {
                            let (Some(iy), Some(ix)) = (source(y, a, sh, pt, h), source(x, b, sw, pl, w))
                            else {
                                continue;
                            };
                            let value = case.input[at(image, c, iy, ix, [h, w])];
                            sum += f64::from(case.kernel[(c * kh + a) * kw + b]) * f64::from(value);
                        }
                    }
                    let clipped = (sum as f32).max(case.clip.lo).min(case.clip.hi);
                    out[at(image, c, y, x, [oh, ow])] = clipped;
                }
            }
        }
    }
    out
}

/// Checks the case on every ISA this CPU has and in the portable code.
fn check(case: &Case) {
    let expected = reference(case);
    for isa in isas_here() {
        let depthwise = Depthwise::new(case.geometry.clone(), &case.kernel, &case.bias, case.clip)
            .unwrap()
            .on_isa(isa)
            .expect("an ISA this CPU has");
        let mut ours = vec![f32::NAN; case.images * case.geometry.output_len()];
        depthwise.run(&case.input, &mut ours).expect("the lengths fit");
        for (i, (o, e)) in ours.iter().zip(&expected).enumerate() {
            assert!(
                within_rounding(*o, *e, 1.0),
                "{isa:?}, output {i}: ours {o}, definition {e} ({:?})",
                case.geometry
            );
        }
    }
}

#[allow(clippy::too_many_arguments)]
fn case(
    layout: Layout,
    channels: usize,
    input_hw: [usize; 2],
    kernel_hw: [usize; 2],
    stride_hw: [usize; 2],
    pad_before: [usize; 2],
    pad_after: [usize; 2],
    images: usize,
    clip: Clip,
    seed: u64,
) -> Result<Case, GeometryError> {
    let geometry = Geometry::new(
        layout, channels, input_hw, kernel_hw, stride_hw, pad_before, pad_after,
    )?;
    let taps = kernel_hw[0] * kernel_hw[1];
    Ok(Case {
        input: values(images * geometry.input_len(), seed),
        kernel: values(channels * taps, seed + 1),
        bias: values(channels, seed + 2),
        geometry,
        images,
        clip,
    })
}

/// The models' own shapes (EfficientNet-Lite0, SSD-MobileNetV2): 3x3 and 5x5, strides 1 and 2, their
/// paddings, the first layer channels-last.
#[test]
fn the_models_shapes_match_the_definition() {
    let relu6 = Clip { lo: 0.0, hi: 6.0 };
    // (layout, channels, square input size, square kernel size, stride, padding before, after)
    type Shape = (Layout, usize, usize, usize, usize, [usize; 2], [usize; 2]);
    let shapes: &[Shape] = &[
        (Layout::ChannelsLast, 32, 112, 3, 1, [1, 1], [1, 1]),
        (Layout::ChannelsLast, 40, 15, 3, 1, [1, 1], [1, 1]),
        (Layout::ChannelsFirst, 24, 112, 3, 2, [0, 0], [1, 1]),
        (Layout::ChannelsFirst, 16, 56, 5, 2, [1, 1], [2, 2]),
        (Layout::ChannelsFirst, 16, 28, 5, 1, [2, 2], [2, 2]),
        (Layout::ChannelsFirst, 48, 14, 5, 1, [2, 2], [2, 2]),
        (Layout::ChannelsFirst, 48, 14, 5, 2, [1, 1], [2, 2]),
        (Layout::ChannelsFirst, 64, 7, 5, 1, [2, 2], [2, 2]),
        (Layout::ChannelsFirst, 32, 19, 3, 2, [1, 1], [1, 1]),
        (Layout::ChannelsFirst, 32, 10, 3, 2, [0, 0], [1, 1]),
        (Layout::ChannelsFirst, 8, 2, 3, 2, [0, 0], [1, 1]),
        (Layout::ChannelsFirst, 8, 1, 3, 1, [1, 1], [1, 1]),
    ];
    for (seed, &(layout, channels, size, k, s, before, after)) in shapes.iter().enumerate() {
        let case = case(
            layout,
            channels,
            [size, size],
            [k, k],
            [s, s],
            before,
            after,
            1,
            relu6,
            seed as u64,
        );
        check(&case.unwrap());
    }
}

#[test]
fn bad_sizes_are_errors_not_panics() {
    let geometry = |input, kernel, stride| {
        Geometry::new(Layout::ChannelsFirst, 2, input, kernel, stride, [0, 0], [0, 0])
    };
    assert_eq!(
        geometry([4, 4], [5, 5], [1, 1]),
        Err(GeometryError::KernelLargerThanInput { kernel: 5, padded: 4 })
    );
    assert_eq!(geometry([4, 4], [3, 3], [0, 1]), Err(GeometryError::Empty));
    let depthwise = Depthwise::new(
        geometry([4, 4], [3, 3], [1, 1]).unwrap(),
        &[0.0; 18],
        &[0.0; 2],
        Clip::NONE,
    )
    .unwrap();
    assert!(
        Depthwise::new(
            geometry([4, 4], [3, 3], [1, 1]).unwrap(),
            &[0.0; 17],
            &[0.0; 2],
            Clip::NONE
        )
        .is_err()
    );
    let mut out = vec![0.0; 8];
    assert_eq!(depthwise.run(&[0.0; 31], &mut out), None);
    assert_eq!(depthwise.run(&[0.0; 32], &mut out), Some(()));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]
    #[test]
    fn any_geometry_matches_the_definition(
        channels_last in any::<bool>(),
        channels in 1usize..41,
        h in 1usize..24,
        w in 1usize..24,
        kh in 1usize..6,
        kw in 1usize..6,
        sh in 1usize..4,
        sw in 1usize..4,
        pads in proptest::array::uniform4(0usize..4),
        images in 1usize..3,
        clip in prop_oneof![Just(Clip::NONE), Just(Clip { lo: 0.0, hi: 6.0 }), Just(Clip { lo: -0.5, hi: 0.25 })],
        seed in any::<u64>(),
    ) {
        let layout = if channels_last { Layout::ChannelsLast } else { Layout::ChannelsFirst };
        let made = case(layout, channels, [h, w], [kh, kw], [sh, sw], [pads[0], pads[1]], [pads[2], pads[3]], images, clip, seed);
        match made {
            Ok(case) => check(&case),
            Err(GeometryError::KernelLargerThanInput { .. }) => prop_assert!(kh > h + pads[0] + pads[2] || kw > w + pads[1] + pads[3]),
            Err(error) => prop_assert!(false, "{error}"),
        }
    }
}

/// A depthwise convolution moved to the other layout (`in_layout`, as the channels-last blocks do) is
/// the one made for it, and gives the same values on the transposed input.
#[test]
fn moved_to_the_other_layout_it_is_the_one_made_for_it() {
    let relu6 = Clip { lo: 0.0, hi: 6.0 };
    let (channels, size) = (37, 11);
    let first = case(
        Layout::ChannelsFirst,
        channels,
        [size, size],
        [3, 3],
        [2, 2],
        [0, 0],
        [1, 1],
        1,
        relu6,
        40,
    )
    .unwrap();
    let made =
        |case: &Case| Depthwise::new(case.geometry.clone(), &case.kernel, &case.bias, case.clip).unwrap();
    let last_geometry = Geometry {
        layout: Layout::ChannelsLast,
        ..first.geometry.clone()
    };
    let moved = made(&first).in_layout(Layout::ChannelsLast).unwrap();
    let direct = Depthwise::new(last_geometry, &first.kernel, &first.bias, relu6).unwrap();
    assert_eq!(moved, direct);
    assert_eq!(moved.in_layout(Layout::ChannelsFirst).unwrap(), made(&first));
    // [C][H][W] -> [H][W][C], and the outputs likewise.
    let pixels = size * size;
    let input_last: Vec<f32> = (0..pixels * channels)
        .map(|at| first.input[(at % channels) * pixels + at / channels])
        .collect();
    let [oh, ow] = first.geometry.output_hw;
    let (mut out_first, mut out_last) = (vec![0.0; channels * oh * ow], vec![0.0; channels * oh * ow]);
    made(&first).run(&first.input, &mut out_first).unwrap();
    moved.run(&input_last, &mut out_last).unwrap();
    for (at, &value) in out_last.iter().enumerate() {
        let (point, c) = (at / channels, at % channels);
        let expected = out_first[c * oh * ow + point];
        assert!(
            within_rounding(value, expected, 1.0),
            "point {point} channel {c}: {value} against {expected}"
        );
    }
}
