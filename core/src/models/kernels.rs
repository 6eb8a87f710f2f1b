//! What our convolution kernels (`depthwise`, `image_conv`) share: running an image kernel over whole
//! images in the code of the ISA it was made for ([`ImageKernel`], [`run_images`]), and writing into
//! memory not yet written. Plain Rust, no tract.

use std::mem::MaybeUninit;

use crate::models::isa::Isa;
#[cfg(target_arch = "x86_64")]
use crate::models::simd::{Avx2, Avx512};
use crate::models::simd::{Portable, Simd};

/// A kernel that convolves images one after another, written once over the vector operations `S`
/// ([`Simd`]) and compiled per ISA: inside a function built for AVX-512F, one for AVX2 + FMA, and plain.
pub(crate) trait ImageKernel {
    /// Values in one image of the input.
    fn input_len(&self) -> usize;
    /// Values in one image of the output.
    fn output_len(&self) -> usize;
    /// The ISA it runs on (chosen when it was made: [`Isa::best`]); `None`: the portable code.
    fn isa(&self) -> Option<Isa>;
    /// Every image of `input` into its place in `output`: the caller has checked that both hold the same
    /// whole number of images. Mark it `#[inline(always)]`, so that each entry compiles it for its ISA.
    ///
    /// # Safety
    /// The CPU has `S`'s instructions.
    unsafe fn convolve_images<S: Simd>(&self, input: &[f32], output: &mut [MaybeUninit<f32>]);
}

/// Runs `kernel` over each image of `input` into `output`, in the build for its ISA. `None` when the two
/// do not hold the same whole number of images; when `Some`, every value of `output` has been written.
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
    match kernel.isa() {
        // SAFETY: the kernel's ISA is one the CPU has (`Isa::best` asked it).
        #[cfg(target_arch = "x86_64")]
        Some(Isa::Avx512) => unsafe { convolve_avx512(kernel, input, output) },
        // SAFETY: as above.
        #[cfg(target_arch = "x86_64")]
        Some(Isa::Avx2) => unsafe { convolve_avx2(kernel, input, output) },
        // SAFETY: the portable code needs no instructions beyond the build's.
        _ => unsafe { kernel.convolve_images::<Portable>(input, output) },
    }
    Some(())
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx2,fma")]
fn convolve_avx512<K: ImageKernel>(kernel: &K, input: &[f32], output: &mut [MaybeUninit<f32>]) {
    // SAFETY: this function is built for AVX-512F and only called where the CPU has it.
    unsafe { kernel.convolve_images::<Avx512>(input, output) }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn convolve_avx2<K: ImageKernel>(kernel: &K, input: &[f32], output: &mut [MaybeUninit<f32>]) {
    // SAFETY: this function is built for AVX2 + FMA and only called where the CPU has them.
    unsafe { kernel.convolve_images::<Avx2>(input, output) }
}

/// `values` seen as memory to write: the kernels write through it, initialised values only.
pub(crate) fn as_uninit(values: &mut [f32]) -> &mut [MaybeUninit<f32>] {
    // SAFETY: `MaybeUninit<f32>` has `f32`'s size and alignment, and every value is initialised; the
    // kernels only ever write initialised values through the view, so `values` stays initialised.
    unsafe { &mut *(std::ptr::from_mut::<[f32]>(values) as *mut [MaybeUninit<f32>]) }
}
