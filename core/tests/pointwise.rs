//! Our 1x1 convolution (`models::pointwise::kernel`, x86-64 with AVX2 + FMA) against the definition:
//! `out[o][p] = clip(bias[o] + sum_i weight[o][i] * x[i][p])`, summed in f64. Any channel counts
//! (whole tiles of six and not) and pixel counts (whole panels of 16 and not, several cache chunks).
#![cfg(target_arch = "x86_64")]
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "tests: a panic is a failed run with its message"
)]

use cobotsense_core::models::depthwise::Clip;
use cobotsense_core::models::pointwise::{Pointwise, PointwiseError};
use proptest::prelude::*;

#[path = "common/kernel_checks.rs"]
mod kernel_checks;
use kernel_checks::{values, within_rounding};

fn check(inputs: usize, outputs: usize, pixels: usize, clip: Clip, seed: u64) {
    assert!(
        Pointwise::supported(),
        "this CPU has no AVX2 + FMA: the pointwise kernel cannot be tested here"
    );
    let (x, weights, bias) = (
        values(inputs * pixels, seed),
        values(inputs * outputs, seed + 1),
        values(outputs, seed + 2),
    );
    let pointwise = Pointwise::new(inputs, outputs, &weights, &bias, clip).unwrap();
    let mut ours = vec![f32::NAN; outputs * pixels];
    pointwise.run(&x, &mut ours).expect("the lengths fit");
    for o in 0..outputs {
        for p in 0..pixels {
            let sum = (0..inputs).fold(f64::from(bias[o]), |sum, i| {
                sum + f64::from(weights[o * inputs + i]) * f64::from(x[i * pixels + p])
            });
            let expected = (sum as f32).max(clip.lo).min(clip.hi);
            let got = ours[o * pixels + p];
            assert!(
                within_rounding(got, expected, (inputs as f32).sqrt()),
                "{inputs} -> {outputs} x {pixels}: out[{o}][{p}] ours {got}, definition {expected}"
            );
        }
    }
}

/// The models' shapes: few input channels on large planes, many on small ones.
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
        check(inputs, outputs, pixels, relu6, seed as u64);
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

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]
    #[test]
    fn any_sizes_match_the_definition(
        inputs in 1usize..80,
        outputs in 1usize..40,
        pixels in 1usize..200,
        clip in prop_oneof![Just(Clip::NONE), Just(Clip { lo: 0.0, hi: 6.0 }), Just(Clip { lo: -0.5, hi: 0.25 })],
        seed in any::<u64>(),
    ) {
        check(inputs, outputs, pixels, clip, seed);
    }
}
