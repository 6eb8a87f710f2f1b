//! The sweep our channels-last kernels share (the depthwise convolution channels-last, the image
//! convolution): output point by point along each row, each point a run of values (channels), and where
//! the windows of `P` neighbouring points lie inside the input's columns, those points together in blocks
//! of two vectors of values, then one ([`PointKernel::points_block`], each row of weights loaded once for
//! the `P` points), the values past the last whole vector and the border points one point at a time
//! ([`PointKernel::point_from`]). `P` is 8 where the ISA has 32 vector registers, else 4.

use std::mem::MaybeUninit;
use std::ops::Range;

use crate::models::geometry::{Geometry, Taps};
use crate::models::simd::Simd;

/// A kernel [`sweep`] runs.
pub(crate) trait PointKernel {
    /// Its geometry (channels last).
    fn geometry(&self) -> &Geometry;
    /// Output values per point.
    fn point_len(&self) -> usize;
    /// Values `at..at + N` of one output point (`out_point` holds the point's values): the bias plus its
    /// `taps` inside the input, `N` lanes held in registers.
    fn point_block<S: Simd, const N: usize>(
        &self,
        image: &[f32],
        taps: &Taps,
        at: usize,
        out_point: &mut [MaybeUninit<f32>],
    );

    /// Values `at..` of the output point `(y, x)`, in blocks of 32, 8 and 1 over its taps (found once).
    #[inline(always)]
    fn point_from<S: Simd>(
        &self,
        image: &[f32],
        [y, x]: [usize; 2],
        mut at: usize,
        out_point: &mut [MaybeUninit<f32>],
    ) {
        let len = self.point_len();
        let taps = Taps::of(self.geometry(), y, x);
        while at + 32 <= len {
            self.point_block::<S, 32>(image, &taps, at, out_point);
            at += 32;
        }
        while at + 8 <= len {
            self.point_block::<S, 8>(image, &taps, at, out_point);
            at += 8;
        }
        while at < len {
            self.point_block::<S, 1>(image, &taps, at, out_point);
            at += 1;
        }
    }

    /// Values `at..at + V * S::LANES` (`V` vectors) of the `P` output points from `(y, x)` along the row, whose windows
    /// lie inside the input's columns; `rows` are the kernel rows inside its rows. `points` starts at the
    /// first point's values.
    ///
    /// # Safety
    /// The CPU has `S`'s instructions.
    unsafe fn points_block<S: Simd, const P: usize, const V: usize>(
        &self,
        image: &[f32],
        yx: [usize; 2],
        rows: Range<usize>,
        at: usize,
        points: &mut [MaybeUninit<f32>],
    );
}

/// Neighbouring output points of a row summed together in a block: as many as keep two vectors of sums
/// each, the weights and the inputs in `S`'s registers (8 with AVX-512's 32, 4 with 16).
pub(crate) const fn points_per_block<S: Simd>() -> usize {
    if S::REGISTERS >= 32 { 8 } else { 4 }
}

/// Every output point of one image of `kernel` into `out` (`[H'][W'][point_len]`).
///
/// # Safety
/// The CPU has `S`'s instructions.
#[inline(always)]
pub(crate) unsafe fn sweep<S: Simd, K: PointKernel>(kernel: &K, image: &[f32], out: &mut [MaybeUninit<f32>]) {
    // SAFETY: the caller's contract.
    unsafe {
        if points_per_block::<S>() == 8 {
            sweep_by::<S, 8, K>(kernel, image, out);
        } else {
            sweep_by::<S, 4, K>(kernel, image, out);
        }
    }
}

/// [`sweep`] in blocks of `P` points.
///
/// # Safety
/// The CPU has `S`'s instructions.
#[inline(always)]
unsafe fn sweep_by<S: Simd, const P: usize, K: PointKernel>(
    kernel: &K,
    image: &[f32],
    out: &mut [MaybeUninit<f32>],
) {
    let g = kernel.geometry();
    let len = kernel.point_len();
    let [out_h, out_w] = g.output_hw;
    let interior = g.interior_columns();
    let pair = 2 * S::LANES;
    for (y, out_row) in out.chunks_exact_mut(out_w * len).enumerate().take(out_h) {
        // The kernel rows inside the input: the same for every point of the row.
        let rows = Taps::of(g, y, 0).rows;
        let mut x = 0;
        while x < out_w {
            let points = &mut out_row[x * len..];
            if interior.contains(&x) && x + P <= interior.end {
                let mut at = 0;
                while at + pair <= len {
                    // SAFETY: the caller's contract: the CPU has `S`'s instructions.
                    unsafe { kernel.points_block::<S, P, 2>(image, [y, x], rows.clone(), at, points) };
                    at += pair;
                }
                if at + S::LANES <= len {
                    // SAFETY: the caller's contract: the CPU has `S`'s instructions.
                    unsafe { kernel.points_block::<S, P, 1>(image, [y, x], rows.clone(), at, points) };
                    at += S::LANES;
                }
                for p in 0..P {
                    kernel.point_from::<S>(image, [y, x + p], at, &mut points[p * len..(p + 1) * len]);
                }
                x += P;
            } else {
                kernel.point_from::<S>(image, [y, x], 0, &mut points[..len]);
                x += 1;
            }
        }
    }
}

/// `V` vectors from the start of `src`.
///
/// # Safety
/// The CPU has `S`'s instructions.
#[inline(always)]
pub(crate) unsafe fn load_vectors<S: Simd, const V: usize>(src: &[f32]) -> [S::V; V] {
    // SAFETY: the caller's contract.
    let zero = unsafe { S::splat(0.0) };
    let mut vectors = [zero; V];
    for (v, vector) in vectors.iter_mut().enumerate() {
        // SAFETY: the caller's contract.
        *vector = unsafe { S::load(&src[v * S::LANES..]) };
    }
    vectors
}

/// Each of `P` points' `V` vectors of sums, clipped to `[lo, hi]`, into its values `at..` (the points `len`
/// values apart in `points`).
///
/// # Safety
/// The CPU has `S`'s instructions.
#[inline(always)]
pub(crate) unsafe fn store_points<S: Simd, const P: usize, const V: usize>(
    sums: &[[S::V; V]; P],
    [lo, hi]: [f32; 2],
    points: &mut [MaybeUninit<f32>],
    [len, at]: [usize; 2],
) {
    // SAFETY: the caller's contract.
    let (lo, hi) = unsafe { (S::splat(lo), S::splat(hi)) };
    for (p, vectors) in sums.iter().enumerate() {
        let point = &mut points[p * len + at..];
        for (v, &sum) in vectors.iter().enumerate() {
            // SAFETY: the caller's contract.
            unsafe { S::store(&mut point[v * S::LANES..], S::clip(sum, lo, hi)) };
        }
    }
}
