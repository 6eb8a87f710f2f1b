//! The 1x1 convolution's tile on x86-64 with AVX-512 (AVX-512F, which has fused multiply-add): six
//! broadcast values by thirty-two lanes (two 512-bit vectors; output channels by pixels, or pixels by
//! output channels into channels-last output), 12 accumulators of the 32 registers, one fused
//! multiply-add per value and vector: the AVX2 tile's outline at twice its width.

use std::arch::x86_64::*;

use super::tile::{Bias, TileDst, TileIsa};
use crate::models::depthwise::Clip;

/// Rows per tile: broadcast values.
const TILE_ROWS: usize = 6;
/// Lanes per tile: two AVX-512 vectors.
const TILE_COLS: usize = 32;

/// Six rows of two vectors.
type Tile = [[__m512; 2]; TILE_ROWS];

/// The tile's ISA for the sweep.
pub(super) struct Avx512;

impl TileIsa for Avx512 {
    const ROWS: usize = TILE_ROWS;
    const COLS: usize = TILE_COLS;
    type Sums = Tile;

    #[inline(always)]
    unsafe fn accumulate(rows: &[f32], lanes: &[f32]) -> Tile {
        // SAFETY: the caller's contract: the CPU has AVX-512F.
        unsafe { accumulate(rows, lanes) }
    }

    #[inline(always)]
    unsafe fn store(sums: &Tile, bias: Bias<'_>, clip: Clip, dst: TileDst<'_>) {
        // SAFETY: the caller's contract: the CPU has AVX-512F.
        unsafe { store(sums, bias, clip, dst) }
    }
}

/// Whether this CPU has AVX-512F (asked once, then cached by `std`).
pub(super) fn supported() -> bool {
    std::is_x86_feature_detected!("avx512f")
}

/// A tile's sums over the input channels: `rows` (`[inputs][6]`) broadcast, `lanes`
/// (`[inputs][32]`) as vectors.
#[target_feature(enable = "avx512f")]
fn accumulate(rows: &[f32], lanes: &[f32]) -> Tile {
    let mut acc = [[_mm512_setzero_ps(); 2]; TILE_ROWS];
    for (values, row) in rows.chunks_exact(TILE_ROWS).zip(lanes.chunks_exact(TILE_COLS)) {
        // SAFETY: `row` holds 32 floats: two unaligned loads of 16.
        let (x0, x1) = unsafe {
            (
                _mm512_loadu_ps(row.as_ptr()),
                _mm512_loadu_ps(row.as_ptr().add(16)),
            )
        };
        for (a, &value) in acc.iter_mut().zip(values) {
            let value = _mm512_set1_ps(value);
            a[0] = _mm512_fmadd_ps(value, x0, a[0]);
            a[1] = _mm512_fmadd_ps(value, x1, a[1]);
        }
    }
    acc
}

/// Writes a tile's sums plus `bias`, clipped, where `dst` says. No closures here: a closure
/// does not inherit this function's AVX-512 (its intrinsics would become calls).
#[target_feature(enable = "avx512f")]
fn store(acc: &Tile, bias: Bias<'_>, clip: Clip, dst: TileDst<'_>) {
    let clip = [_mm512_set1_ps(clip.lo), _mm512_set1_ps(clip.hi)];
    if dst.cols == TILE_COLS {
        for (r, (sums, row)) in acc.iter().zip(dst.rows.chunks_exact_mut(dst.stride)).enumerate() {
            let [left, right] = finish(sums, bias, r, clip);
            let to = row[dst.at..dst.at + TILE_COLS].as_mut_ptr().cast::<f32>();
            // SAFETY: `to` addresses 32 floats of `row` (`MaybeUninit<f32>` is laid out as `f32`): two
            // unaligned stores of 16, straight into the output.
            unsafe {
                _mm512_storeu_ps(to, left);
                _mm512_storeu_ps(to.add(16), right);
            }
        }
        return;
    }
    // The last lanes (pixels or channels): through plain floats, only the `cols` that exist.
    let mut values = [[0.0; TILE_COLS]; TILE_ROWS];
    for (r, (sums, row)) in acc.iter().zip(&mut values).enumerate() {
        let [left, right] = finish(sums, bias, r, clip);
        // SAFETY: `row` holds 32 floats: two unaligned stores of 16.
        unsafe {
            _mm512_storeu_ps(row.as_mut_ptr(), left);
            _mm512_storeu_ps(row.as_mut_ptr().add(16), right);
        }
    }
    dst.write_values(&values);
}

/// Row `r` of a tile's sums plus its bias, clipped to `[lo, hi]`.
#[inline]
#[target_feature(enable = "avx512f")]
fn finish(sums: &[__m512; 2], bias: Bias<'_>, r: usize, [lo, hi]: [__m512; 2]) -> [__m512; 2] {
    let [b0, b1] = match bias {
        Bias::PerRow(bias) => [_mm512_set1_ps(bias[r]); 2],
        // SAFETY: a lane's bias holds 32 floats: two unaligned loads of 16.
        Bias::PerLane(bias) => unsafe {
            [
                _mm512_loadu_ps(bias.as_ptr()),
                _mm512_loadu_ps(bias.as_ptr().add(16)),
            ]
        },
    };
    [
        _mm512_min_ps(_mm512_max_ps(_mm512_add_ps(sums[0], b0), lo), hi),
        _mm512_min_ps(_mm512_max_ps(_mm512_add_ps(sums[1], b1), lo), hi),
    ]
}
