//! What our convolution kernels (`depthwise`, `image_conv`, `pointwise`) share: asking the CPU for AVX2 +
//! FMA, the multiply-add they compile either way, the check that a buffer holds whole images, and writing
//! into memory not yet written. Plain Rust, no tract.

use std::mem::MaybeUninit;

/// Whether this CPU runs the kernels' AVX2 + FMA code (asked once, then cached by `std`).
#[cfg(target_arch = "x86_64")]
pub(crate) fn avx2_fma() -> bool {
    std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma")
}

/// `k * x + acc`: one fused multiply-add where the caller's code is compiled for FMA.
#[inline(always)]
pub(crate) fn madd<const FMA: bool>(k: f32, x: f32, acc: f32) -> f32 {
    if FMA { k.mul_add(x, acc) } else { k * x + acc }
}

/// Whether `input` and `output` hold the same whole number of images of `input_len` and `output_len`
/// values.
pub(crate) fn whole_images<T>(input: &[f32], input_len: usize, output: &[T], output_len: usize) -> bool {
    let images = input.len() / input_len;
    input.len() == images * input_len && output.len() == images * output_len
}

/// `values` seen as memory to write: the kernels write through it, initialised values only.
pub(crate) fn as_uninit(values: &mut [f32]) -> &mut [MaybeUninit<f32>] {
    // SAFETY: `MaybeUninit<f32>` has `f32`'s size and alignment, and every value is initialised; the
    // kernels only ever write initialised values through the view, so `values` stays initialised.
    unsafe { &mut *(std::ptr::from_mut::<[f32]>(values) as *mut [MaybeUninit<f32>]) }
}
