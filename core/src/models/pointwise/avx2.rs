//! The 1x1 convolution's tile on x86-64 with AVX2 + FMA: six broadcast values by sixteen lanes (two
//! 256-bit vectors; output channels by pixels, or pixels by output channels into channels-last
//! output), 12 accumulators of the 16 registers, one fused multiply-add per value and vector.

use std::arch::x86_64::*;

use super::tile::{Bias, TileDst, TileIsa};
use crate::models::depthwise::Clip;

/// Rows per tile: broadcast values.
const TILE_ROWS: usize = 6;
/// Lanes per tile: two AVX vectors.
const TILE_COLS: usize = 16;

/// Six rows of two vectors.
type Tile = [[__m256; 2]; TILE_ROWS];

/// The tile's ISA for the sweep.
pub(super) struct Avx2;

impl TileIsa for Avx2 {
    const ROWS: usize = TILE_ROWS;
    const COLS: usize = TILE_COLS;
    type Sums = Tile;

    #[inline(always)]
    unsafe fn accumulate(rows: &[f32], lanes: &[f32]) -> Tile {
        // SAFETY: the caller's contract: the CPU has AVX2 and FMA.
        unsafe { accumulate(rows, lanes) }
    }

    #[inline(always)]
    unsafe fn store(sums: &Tile, bias: Bias<'_>, clip: Clip, dst: TileDst<'_>) {
        // SAFETY: the caller's contract: the CPU has AVX2 and FMA.
        unsafe { store(sums, bias, clip, dst) }
    }
}

/// Whether this CPU has AVX2 and FMA.
pub(super) fn supported() -> bool {
    crate::models::kernels::avx2_fma()
}

/// A tile's sums over the input channels: `rows` (`[inputs][6]`) broadcast, `lanes`
/// (`[inputs][16]`) as vectors.
#[target_feature(enable = "avx2,fma")]
fn accumulate(rows: &[f32], lanes: &[f32]) -> Tile {
    let mut acc = [[_mm256_setzero_ps(); 2]; TILE_ROWS];
    for (values, row) in rows.chunks_exact(TILE_ROWS).zip(lanes.chunks_exact(TILE_COLS)) {
        // SAFETY: `row` holds 16 floats: two unaligned loads of 8.
        let (x0, x1) = unsafe {
            (
                _mm256_loadu_ps(row.as_ptr()),
                _mm256_loadu_ps(row.as_ptr().add(8)),
            )
        };
        for (a, &value) in acc.iter_mut().zip(values) {
            let value = _mm256_set1_ps(value);
            a[0] = _mm256_fmadd_ps(value, x0, a[0]);
            a[1] = _mm256_fmadd_ps(value, x1, a[1]);
        }
    }
    acc
}

/// Writes a tile's sums plus `bias`, clipped, where `dst` says. No closures here: a closure
/// does not inherit this function's AVX2 (its intrinsics became calls).
#[target_feature(enable = "avx2,fma")]
fn store(acc: &Tile, bias: Bias<'_>, clip: Clip, dst: TileDst<'_>) {
    let clip = [_mm256_set1_ps(clip.lo), _mm256_set1_ps(clip.hi)];
    if dst.cols == TILE_COLS {
        for (r, (sums, row)) in acc.iter().zip(dst.rows.chunks_exact_mut(dst.stride)).enumerate() {
            let [left, right] = finish(sums, bias, r, clip);
            let to = row[dst.at..dst.at + TILE_COLS].as_mut_ptr().cast::<f32>();
            // SAFETY: `to` addresses 16 floats of `row` (`MaybeUninit<f32>` is laid out as `f32`): two
            // unaligned stores of 8, straight into the output.
            unsafe {
                _mm256_storeu_ps(to, left);
                _mm256_storeu_ps(to.add(8), right);
            }
        }
        return;
    }
    // The last lanes (pixels or channels): through plain floats, only the `cols` that exist.
    let mut values = [[0.0; TILE_COLS]; TILE_ROWS];
    for (r, (sums, row)) in acc.iter().zip(&mut values).enumerate() {
        let [left, right] = finish(sums, bias, r, clip);
        // SAFETY: `row` holds 16 floats: two unaligned stores of 8.
        unsafe {
            _mm256_storeu_ps(row.as_mut_ptr(), left);
            _mm256_storeu_ps(row.as_mut_ptr().add(8), right);
        }
    }
    dst.write_values(&values);
}

/// Row `r` of a tile's sums plus its bias, clipped to `[lo, hi]`.
#[inline]
#[target_feature(enable = "avx2,fma")]
fn finish(sums: &[__m256; 2], bias: Bias<'_>, r: usize, [lo, hi]: [__m256; 2]) -> [__m256; 2] {
    let [b0, b1] = match bias {
        Bias::PerRow(bias) => [_mm256_set1_ps(bias[r]); 2],
        // SAFETY: a lane's bias holds 16 floats: two unaligned loads of 8.
        Bias::PerLane(bias) => unsafe {
            [
                _mm256_loadu_ps(bias.as_ptr()),
                _mm256_loadu_ps(bias.as_ptr().add(8)),
            ]
        },
    };
    [
        _mm256_min_ps(_mm256_max_ps(_mm256_add_ps(sums[0], b0), lo), hi),
        _mm256_min_ps(_mm256_max_ps(_mm256_add_ps(sums[1], b1), lo), hi),
    ]
}
