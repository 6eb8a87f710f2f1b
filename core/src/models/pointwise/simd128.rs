//! The 1x1 convolution's tile on wasm32 with SIMD128: four broadcast values by eight lanes (two
//! 128-bit vectors; output channels by pixels, or pixels by output channels into channels-last
//! output), 8 accumulators, as in the GEMM kernel (`models::wasm_gemm`): with the two pixel
//! vectors, a splat and a product, 12 of the 15 SIMD registers V8 gives wasm on x86-64, so nothing
//! spills. There is no fused multiply-add in SIMD128: a product then a sum.

use std::arch::wasm32::*;

use super::tile::{Bias, TileDst, TileIsa};
use crate::models::depthwise::Clip;

/// Rows per tile: broadcast values.
const TILE_ROWS: usize = 4;
/// Lanes per tile: two `v128`.
const TILE_COLS: usize = 8;

/// Four rows of two vectors.
type Tile = [[v128; 2]; TILE_ROWS];

/// The tile's ISA for the sweep (always there: the build has SIMD128, this module exists only then).
pub(super) struct Simd128;

impl TileIsa for Simd128 {
    const ROWS: usize = TILE_ROWS;
    const COLS: usize = TILE_COLS;
    type Sums = Tile;

    #[inline(always)]
    unsafe fn accumulate(rows: &[f32], lanes: &[f32]) -> Tile {
        accumulate(rows, lanes)
    }

    #[inline(always)]
    unsafe fn store(sums: &Tile, bias: Bias<'_>, clip: Clip, dst: TileDst<'_>) {
        store(sums, bias, clip, dst)
    }
}

/// A tile's sums over the input channels: `rows` (`[inputs][4]`) broadcast, `lanes`
/// (`[inputs][8]`) as vectors.
#[inline(always)]
fn accumulate(rows: &[f32], lanes: &[f32]) -> Tile {
    let mut acc = [[f32x4_splat(0.0); 2]; TILE_ROWS];
    for (values, row) in rows.chunks_exact(TILE_ROWS).zip(lanes.chunks_exact(TILE_COLS)) {
        // SAFETY: `row` holds 8 floats: two unaligned loads of 4.
        let (x0, x1) = unsafe {
            (
                v128_load(row.as_ptr().cast::<v128>()),
                v128_load(row.as_ptr().add(4).cast::<v128>()),
            )
        };
        for (a, value) in acc.iter_mut().zip(values) {
            // SAFETY: `value` is one float of `values`: a 4-byte load, splat.
            let value = unsafe { v128_load32_splat(std::ptr::from_ref(value).cast::<u32>()) };
            a[0] = f32x4_add(a[0], f32x4_mul(value, x0));
            a[1] = f32x4_add(a[1], f32x4_mul(value, x1));
        }
    }
    acc
}

/// A tile's sums plus `bias`, clipped: two vectors per row. `pmax` / `pmin` (one x86 instruction each,
/// where `f32x4_max` / `min` are several): `lo` where the sum is below it, `hi` where above, the sum
/// itself otherwise (a NaN sum stays NaN).
#[inline(always)]
fn finish(acc: &Tile, bias: Bias<'_>, clip: Clip) -> Tile {
    let (lo, hi) = (f32x4_splat(clip.lo), f32x4_splat(clip.hi));
    let clipped = |sum, bias| f32x4_pmin(f32x4_pmax(f32x4_add(sum, bias), lo), hi);
    match bias {
        Bias::PerRow(bias) => std::array::from_fn(|r| acc[r].map(|sum| clipped(sum, f32x4_splat(bias[r])))),
        Bias::PerLane(bias) => {
            let lanes = bias.as_ptr().cast::<v128>();
            // SAFETY: a lane's bias holds 8 floats: two unaligned loads of 4.
            let lanes = unsafe { [v128_load(lanes), v128_load(lanes.add(1))] };
            acc.map(|[left, right]| [clipped(left, lanes[0]), clipped(right, lanes[1])])
        }
    }
}

/// Writes a tile's sums plus `bias`, clipped, where `dst` says.
#[inline(always)]
fn store(acc: &Tile, bias: Bias<'_>, clip: Clip, dst: TileDst<'_>) {
    let vectors = finish(acc, bias, clip);
    if dst.cols < TILE_COLS {
        // The last lanes (pixels or channels): through plain floats, only the `cols` that exist.
        let mut values = [[0.0; TILE_COLS]; TILE_ROWS];
        for (row, [left, right]) in values.iter_mut().zip(&vectors) {
            let to = row.as_mut_ptr().cast::<v128>();
            // SAFETY: `row` holds 8 floats: two unaligned stores of 4.
            unsafe {
                v128_store(to, *left);
                v128_store(to.add(1), *right);
            }
        }
        dst.write_values(&values);
        return;
    }
    for ([left, right], row) in vectors.iter().zip(dst.rows.chunks_exact_mut(dst.stride)) {
        let to = row[dst.at..dst.at + TILE_COLS].as_mut_ptr().cast::<v128>();
        // SAFETY: `to` addresses 8 floats of `row` (`MaybeUninit<f32>` is laid out as `f32`): two
        // unaligned stores of 4, straight into the output.
        unsafe {
            v128_store(to, *left);
            v128_store(to.add(1), *right);
        }
    }
}
