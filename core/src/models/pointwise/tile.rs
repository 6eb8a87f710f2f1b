//! What the ISAs' tiles of the 1x1 convolution (`avx2`, `simd128`) share with its sweep (`kernel`): a
//! tile's bias, and writing part tiles.

use std::mem::MaybeUninit;

/// A tile's bias: one per row (the rows are output channels) or one per lane (the lanes are).
#[derive(Debug, Clone, Copy)]
pub(super) enum Bias<'a> {
    /// One value per row of the tile.
    PerRow(&'a [f32]),
    /// One value per lane of the tile.
    PerLane(&'a [f32]),
}

/// Writes the first `cols` lanes of each row of a tile's `values` (its sums plus bias, clipped, as
/// plain floats) to `dst` (its rows `stride` apart, as many as `dst` holds, each from lane `at`): the
/// ISAs' stores of part tiles.
pub(super) fn write_values<const LANES: usize>(
    values: &[[f32; LANES]],
    dst: &mut [MaybeUninit<f32>],
    stride: usize,
    at: usize,
    cols: usize,
) {
    for (row, dst) in values.iter().zip(dst.chunks_exact_mut(stride)) {
        for (to, &value) in dst[at..at + cols].iter_mut().zip(row) {
            to.write(value);
        }
    }
}
