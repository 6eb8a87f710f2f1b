//! Our first convolution of the models (over the RGB image, channels last) in tract's plans, natively.
//!
//! Why: tract ran it as an im2col product (`m:32 k:27 n:22500`, 2.5-3.1 ms per person-detector run at
//! 7 GMAC/s, BENCHMARKS.md): 27 values per output point is too short a product for its kernels.
//!
//! How: after tract's declutter, [`rewrite`] puts an `ImageConvOp` in place of each f32 channels-last
//! `Conv` over at most four input channels and the clip after it; [`kernel`] sums each output point's
//! window directly, a vector over the output channels. In wasm32 tract's product stays (it runs there
//! with our matrix kernel, `wasm_gemm`). [`use_ours`]`(false)` keeps tract's (comparisons; for models
//! loaded after the call).

pub(crate) mod kernel;
mod op;
mod rewrite;

use std::sync::atomic::{AtomicBool, Ordering};

pub use kernel::ImageConv;
pub use op::OP_NAME;
pub use rewrite::MAX_INPUTS;
pub(crate) use rewrite::rewrite;

static USE_OURS: AtomicBool = AtomicBool::new(true);

/// Whether models loaded from now on run their image convolutions with ours (the default, natively) or
/// tract's.
pub fn use_ours(ours: bool) {
    USE_OURS.store(ours, Ordering::Relaxed);
}

/// Whether [`rewrite`] runs: natively, unless [`use_ours`]`(false)`.
pub(crate) fn ours() -> bool {
    USE_OURS.load(Ordering::Relaxed) && cfg!(not(target_arch = "wasm32"))
}
