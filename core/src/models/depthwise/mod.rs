//! Our depthwise convolution in tract's plans, natively (the kernel builds everywhere; in wasm32 tract's op
//! stays, see [`ours`]).
//!
//! Why: natively tract spent 25-45 % of a MobileNetV2 / EfficientNet run in its depthwise op (BENCHMARKS.md),
//! most of it on the border zones of small planes (a 7x7 plane with a 5x5 kernel is nearly all border)
//! and on rows too short for its vector loop; the ReLU6 after each one was a pass of its own.
//!
//! How: after tract's declutter, [`rewrite`] puts a [`DepthwiseOp`] in place of each f32 depthwise
//! `Conv` and the ReLU / ReLU6 (`Max` and `Min` by constants) after it; the arithmetic is in
//! [`kernel`] (padding copied once per channel into phase planes, one flat vector sweep, bias and clip
//! fused; AVX-512F or AVX2 + FMA where the CPU has them, [`crate::models::simd`]). tract then optimises the rest of the model as before.
//! [`use_ours`]`(false)` keeps tract's own op (comparisons; for models loaded after the call).

pub(crate) mod kernel;
mod op;
mod rewrite;

use std::sync::atomic::{AtomicBool, Ordering};

pub use kernel::{Clip, Depthwise, Geometry, GeometryError, Layout, WeightsError};
pub(crate) use op::DepthwiseOp;
pub use op::OP_NAME;
pub(crate) use rewrite::rewrite;

static USE_OURS: AtomicBool = AtomicBool::new(true);

/// Whether models loaded from now on run their depthwise convolutions with ours (the default) or tract's.
pub fn use_ours(ours: bool) {
    USE_OURS.store(ours, Ordering::Relaxed);
}

/// Whether [`rewrite`] runs: natively, unless [`use_ours`]`(false)`. Not in wasm32: there tract plans the
/// models' depthwise layers channels-last, where this op (no FMA, 32-channel blocks over V8's 16 SIMD
/// registers) made the browser's models 1.2-1.4x slower (BENCHMARKS.md); tract's op stays there.
pub(crate) fn ours() -> bool {
    USE_OURS.load(Ordering::Relaxed) && cfg!(not(target_arch = "wasm32"))
}
