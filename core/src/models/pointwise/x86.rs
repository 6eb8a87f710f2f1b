//! The x86-64 tiles of the 1x1 convolution, written once over the vector width: six broadcast values by
//! two vectors per row (output channels by pixels, or pixels by output channels into channels-last
//! output), 12 accumulators, one fused multiply-add per value and vector. `avx2` (256-bit: 6 x 16) and
//! `avx512` (512-bit: 6 x 32) each make theirs with [`x86_tile!`], naming their vector type and
//! intrinsics. No closures in the tile's functions: a closure does not inherit its function's
//! `#[target_feature]` (the intrinsics would become calls).

/// Defines a tile type `$isa` implementing `TileIsa` on `$vector`s of `$lanes` floats, its functions
/// compiled for `$feature`.
macro_rules! x86_tile {
    (
        isa: $isa:ident, feature: $feature:literal, vector: $vector:ty, lanes: $lanes:literal,
        zero: $zero:ident, load: $load:ident, store: $store:ident, splat: $splat:ident,
        fmadd: $fmadd:ident, add: $add:ident, min: $min:ident, max: $max:ident $(,)?
    ) => {
        use std::arch::x86_64::*;

        use $crate::models::depthwise::Clip;
        use $crate::models::pointwise::tile::{Bias, TileDst, TileIsa};

        /// Rows per tile: broadcast values.
        const TILE_ROWS: usize = 6;
        /// Lanes per tile: two vectors.
        const TILE_COLS: usize = 2 * $lanes;

        /// Six rows of two vectors.
        type Tile = [[$vector; 2]; TILE_ROWS];

        /// The tile's ISA for the sweep.
        pub(super) struct $isa;

        impl TileIsa for $isa {
            const ROWS: usize = TILE_ROWS;
            const COLS: usize = TILE_COLS;
            type Sums = Tile;

            #[inline(always)]
            unsafe fn accumulate(rows: &[f32], lanes: &[f32]) -> Tile {
                // SAFETY: the caller's contract: the CPU has the tile's instructions.
                unsafe { accumulate(rows, lanes) }
            }

            #[inline(always)]
            unsafe fn store(sums: &Tile, bias: Bias<'_>, clip: Clip, dst: TileDst<'_>) {
                // SAFETY: the caller's contract: the CPU has the tile's instructions.
                unsafe { store(sums, bias, clip, dst) }
            }
        }

        /// A tile's sums over the input channels: `rows` (`[inputs][TILE_ROWS]`) broadcast, `lanes`
        /// (`[inputs][TILE_COLS]`) as vectors.
        #[target_feature(enable = $feature)]
        fn accumulate(rows: &[f32], lanes: &[f32]) -> Tile {
            let mut acc = [[$zero(); 2]; TILE_ROWS];
            for (values, row) in rows
                .chunks_exact(TILE_ROWS)
                .zip(lanes.chunks_exact(TILE_COLS))
            {
                // SAFETY: `row` holds two vectors of floats: two unaligned loads.
                let (x0, x1) = unsafe { ($load(row.as_ptr()), $load(row.as_ptr().add($lanes))) };
                for (a, &value) in acc.iter_mut().zip(values) {
                    let value = $splat(value);
                    a[0] = $fmadd(value, x0, a[0]);
                    a[1] = $fmadd(value, x1, a[1]);
                }
            }
            acc
        }

        /// Writes a tile's sums plus `bias`, clipped, where `dst` says.
        #[target_feature(enable = $feature)]
        fn store(acc: &Tile, bias: Bias<'_>, clip: Clip, dst: TileDst<'_>) {
            let clip = [$splat(clip.lo), $splat(clip.hi)];
            if dst.cols == TILE_COLS {
                for (r, (sums, row)) in acc
                    .iter()
                    .zip(dst.rows.chunks_exact_mut(dst.stride))
                    .enumerate()
                {
                    let [left, right] = finish(sums, bias, r, clip);
                    let to = row[dst.at..dst.at + TILE_COLS].as_mut_ptr().cast::<f32>();
                    // SAFETY: `to` addresses two vectors of floats of `row` (`MaybeUninit<f32>` is laid
                    // out as `f32`): two unaligned stores, straight into the output.
                    unsafe {
                        $store(to, left);
                        $store(to.add($lanes), right);
                    }
                }
                return;
            }
            // The last lanes (pixels or channels): through plain floats, only the `cols` that exist.
            let mut values = [[0.0; TILE_COLS]; TILE_ROWS];
            for (r, (sums, row)) in acc.iter().zip(&mut values).enumerate() {
                let [left, right] = finish(sums, bias, r, clip);
                // SAFETY: `row` holds two vectors of floats: two unaligned stores.
                unsafe {
                    $store(row.as_mut_ptr(), left);
                    $store(row.as_mut_ptr().add($lanes), right);
                }
            }
            dst.write_values(&values);
        }

        /// Row `r` of a tile's sums plus its bias, clipped to `[lo, hi]`.
        #[inline]
        #[target_feature(enable = $feature)]
        fn finish(sums: &[$vector; 2], bias: Bias<'_>, r: usize, [lo, hi]: [$vector; 2]) -> [$vector; 2] {
            let [b0, b1] = match bias {
                Bias::PerRow(bias) => [$splat(bias[r]); 2],
                // SAFETY: a lane's bias holds two vectors of floats: two unaligned loads.
                Bias::PerLane(bias) => unsafe { [$load(bias.as_ptr()), $load(bias.as_ptr().add($lanes))] },
            };
            [
                $min($max($add(sums[0], b0), lo), hi),
                $min($max($add(sums[1], b1), lo), hi),
            ]
        }
    };
}

pub(super) use x86_tile;
