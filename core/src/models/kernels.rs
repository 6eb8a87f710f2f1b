//! What our convolution kernels (`depthwise`, `image_conv`, `pointwise`) share: asking the CPU for AVX2 +
//! FMA, the multiply-add they compile either way, running an image kernel over whole images in the CPU's
//! best code ([`ImageKernel`], [`run_images`]), and writing into memory not yet written. Plain Rust, no
//! tract.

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

/// A kernel that convolves images one after another, written once over `FMA` and compiled twice: plain,
/// and inside a function built for AVX2 + FMA (where `FMA` is true, [`madd`] is one instruction and the
/// loops vectorise for 256-bit registers).
pub(crate) trait ImageKernel {
    /// Values in one image of the input.
    fn input_len(&self) -> usize;
    /// Values in one image of the output.
    fn output_len(&self) -> usize;
    /// Every image of `input` into its place in `output`: the caller has checked that both hold the same
    /// whole number of images. Mark it `#[inline(always)]`, so that each entry compiles it for its CPU.
    fn convolve_images<const FMA: bool>(&self, input: &[f32], output: &mut [MaybeUninit<f32>]);
}

/// Runs `kernel` over each image of `input` into `output`, in its AVX2 + FMA build where the CPU has
/// both. `None` when the two do not hold the same whole number of images; when `Some`, every value of
/// `output` has been written.
pub(crate) fn run_images<K: ImageKernel>(
    kernel: &K,
    input: &[f32],
    output: &mut [MaybeUninit<f32>],
) -> Option<()> {
    let (input_len, output_len) = (kernel.input_len(), kernel.output_len());
    let images = input.len() / input_len;
    if input.len() != images * input_len || output.len() != images * output_len {
        return None;
    }
    #[cfg(target_arch = "x86_64")]
    if avx2_fma() {
        // SAFETY: the CPU has AVX2 and FMA, asked just above.
        unsafe { convolve_avx2_fma(kernel, input, output) };
        return Some(());
    }
    kernel.convolve_images::<false>(input, output);
    Some(())
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn convolve_avx2_fma<K: ImageKernel>(kernel: &K, input: &[f32], output: &mut [MaybeUninit<f32>]) {
    kernel.convolve_images::<true>(input, output);
}

/// `values` seen as memory to write: the kernels write through it, initialised values only.
pub(crate) fn as_uninit(values: &mut [f32]) -> &mut [MaybeUninit<f32>] {
    // SAFETY: `MaybeUninit<f32>` has `f32`'s size and alignment, and every value is initialised; the
    // kernels only ever write initialised values through the view, so `values` stays initialised.
    unsafe { &mut *(std::ptr::from_mut::<[f32]>(values) as *mut [MaybeUninit<f32>]) }
}
