//! What the kernels' property tests (`depthwise.rs`, `image_conv.rs`, `pointwise.rs`) share: reproducible
//! test values, the ISAs to check, the input position a convolution tap reads, and the tolerance between a
//! kernel's f32 sums and the definition summed in f64.

pub use cobotsense_core::models::isa::here as isas_here;

/// `n` floats in [-2, 2) from a 64-bit linear congruential generator seeded with `seed` (every case's
/// input, weights and bias).
pub fn values(n: usize, seed: u64) -> Vec<f32> {
    let mut state = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    (0..n)
        .map(|_| {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 40) as f32 / (1u64 << 24) as f32) * 4.0 - 2.0
        })
        .collect()
}

/// The input row (or column) that output `out`'s tap `tap` reads: `out * stride + tap - pad`, or `None`
/// where that falls in the zero padding (before the input or at or past `size`).
#[allow(dead_code, reason = "pointwise.rs has no taps")]
pub fn source(out: usize, tap: usize, stride: usize, pad: usize, size: usize) -> Option<usize> {
    (out * stride + tap).checked_sub(pad).filter(|&i| i < size)
}

/// Whether a kernel's `got` is the definition's `expected` up to float rounding: `1e-4` relative (plus
/// as much absolute), times `scale` for sums whose rounding grows with their length.
pub fn within_rounding(got: f32, expected: f32, scale: f32) -> bool {
    (got - expected).abs() <= 1e-4 * (1.0 + expected.abs()) * scale
}
