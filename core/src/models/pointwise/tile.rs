//! What the ISAs' tiles of the 1x1 convolution (`avx512`, `avx2`, `simd128`) share with its sweep
//! (`kernel`): what a tile is to the sweep, its bias, where its rows go, and writing part tiles.

use std::mem::MaybeUninit;

use crate::models::depthwise::Clip;

/// One ISA's tile as the sweep runs it: `ROWS` broadcast values by `COLS` vector lanes.
pub(super) trait TileIsa {
    /// Broadcast values per tile.
    const ROWS: usize;
    /// Vector lanes per tile.
    const COLS: usize;
    /// A tile's sums, in vector registers.
    type Sums;

    /// The sums over the input channels of `rows` (`[inputs][ROWS]`, broadcast) by `lanes`
    /// (`[inputs][COLS]`, as vectors).
    ///
    /// # Safety
    /// The CPU has the ISA's instructions.
    unsafe fn accumulate(rows: &[f32], lanes: &[f32]) -> Self::Sums;

    /// Writes `sums` plus `bias`, clipped, where `dst` says.
    ///
    /// # Safety
    /// The CPU has the ISA's instructions.
    unsafe fn store(sums: &Self::Sums, bias: Bias<'_>, clip: Clip, dst: TileDst<'_>);
}

/// A tile's bias: one per row (the rows are output channels) or one per lane (the lanes are).
#[derive(Debug, Clone, Copy)]
pub(super) enum Bias<'a> {
    /// One value per row of the tile.
    PerRow(&'a [f32]),
    /// One value per lane of the tile.
    PerLane(&'a [f32]),
}

/// Where a tile's rows go: lanes `at .. at + cols` of each row of `rows` (rows `stride` apart, as many
/// as `rows` holds: fewer than the tile's in the last tile).
pub(super) struct TileDst<'a> {
    pub rows: &'a mut [MaybeUninit<f32>],
    pub stride: usize,
    pub at: usize,
    pub cols: usize,
}

impl TileDst<'_> {
    /// Writes the first `cols` lanes of each row of a tile's `values` (its sums plus bias, clipped, as
    /// plain floats): the ISAs' stores of part tiles.
    pub(super) fn write_values<const LANES: usize>(self, values: &[[f32; LANES]]) {
        for (row, dst) in values.iter().zip(self.rows.chunks_exact_mut(self.stride)) {
            for (to, &value) in dst[self.at..self.at + self.cols].iter_mut().zip(row) {
                to.write(value);
            }
        }
    }
}
