//! Our 1x1 convolution in tract's plans: natively on x86-64 with AVX-512F or AVX2 and FMA (the widest
//! the CPU has, asked at run time), and in the browser (wasm32 with SIMD128).
//!
//! Why: natively the 1x1 convolutions (tract's `EinSum` -> `OptMatMul`, with an `OptMatMulPack` of the
//! activations before each) were 55-65 % of a run after our depthwise op, the small-`k` ones (16-32
//! input channels on 150x150 planes) at a quarter of the CPU's multiply-add rate.
//!
//! How: after tract's declutter, [`rewrite`] puts a [`PointwiseOp`] in place of each f32 `EinSum`
//! `[i, h, w] x [o, i] -> [o, h, w]` with constant weights, with the per-channel `Add` (bias) and the
//! `Max` / `Min` by constants after it; [`kernel`] reads the planes where they lie (no packing per
//! run); [`avx512`], [`avx2`] (both written by [`x86`]) and [`simd128`] give its tile on each ISA
//! ([`tile`]: what they share; [`crate::models::isa`]: which one a CPU runs). Elsewhere (x86-64 CPUs without AVX2/FMA, other architectures)
//! tract's products stay. [`use_ours`]`(false)` keeps tract's (comparisons; for
//! models loaded after the call).

#[cfg(target_arch = "x86_64")]
mod avx2;
#[cfg(target_arch = "x86_64")]
mod avx512;
pub(crate) mod kernel;
mod op;
mod rewrite;
#[cfg(target_arch = "wasm32")]
mod simd128;
mod tile;
#[cfg(target_arch = "x86_64")]
mod x86;

use std::sync::atomic::{AtomicBool, Ordering};

pub use kernel::{Layout, Layouts, Pointwise, PointwiseError};
pub use op::OP_NAME;
pub(crate) use op::PointwiseOp;
pub(crate) use rewrite::rewrite;

static USE_OURS: AtomicBool = AtomicBool::new(true);

/// Whether models loaded from now on run their 1x1 convolutions with ours (the default, where the CPU
/// can) or tract's.
pub fn use_ours(ours: bool) {
    USE_OURS.store(ours, Ordering::Relaxed);
}

pub(crate) fn ours() -> bool {
    USE_OURS.load(Ordering::Relaxed) && Pointwise::supported()
}
