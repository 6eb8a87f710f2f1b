//! Our f32 matrix-product kernel for wasm32 + SIMD128, registered in tract's own kernel dispatch.
//!
//! Why: in the browser the 1x1 convolutions' products are ~80 % of a MobileNetV2 run, and tract's wasm
//! GEMM kernel (`wasm_f32_8x8`) keeps 16 accumulators live, as many as V8 has SIMD registers on
//! x86-64 (xmm0-15, one of them V8's scratch), so every k step spills; it also stores a tile lane by
//! lane (64 extracts and scalar stores per 8x8 tile). This kernel keeps a 4 x 8 tile (8 accumulators,
//! plus 2 vectors of B, a splat of A and a product: 12 registers), splats A with `v128.load32_splat`,
//! and stores a tile whose columns are contiguous with two `v128.store`s per row, one whose rows are
//! contiguous by two 4x4 transposes. Measured in Chromium (BENCHMARKS.md): the products of the OIDv4
//! detector 65.3 -> 55-58 ms; a 5 x 8 tile was slower, an 8 x 8 one (spilling) much slower.
//!
//! How: tract-linalg's public extension points, the ones its own kernels use: the kernel is a
//! `DynKernel` (packings `f32::packing(4)` for A and `f32::packing(8)` for B: tract packs the
//! operands) submitted as an `MmmRoutine`, and an `MmmTier` above tract's wasm tier names it for every
//! f32 product with n > 1 (matrix-vector products stay tract's `wasm_f32_*x1`). It runs tract's whole
//! fused-op list (`FusedKerSpec`), so every fusion tract makes still holds. `use_ours(false)` hands the
//! choice back to tract (comparisons; it applies to models optimised after the call).

use std::arch::wasm32::*;
use std::sync::atomic::{AtomicBool, Ordering};

use tract_linalg::isa::{Arch, IsaSet};
use tract_linalg::mmm::{DynKernel, FusedKerSpec, MatMatMul, OutputStoreKer, Query, Suitable};
use tract_linalg::mmm_routines::MmmRoutine;
use tract_linalg::mmm_tiers::MmmTier;
use tract_linalg::pack::Packing;
use tract_onnx::prelude::tract_linalg;
use tract_onnx::prelude::{Datum, DatumType};
use tract_onnx::tract_core::internal::inventory;

/// Rows of a tile (the m side: four accumulators per half).
pub const ROWS: usize = 4;
/// Columns of a tile (two `v128` per row).
pub const COLS: usize = 8;

/// The kernel's name, as tract reports it in a product's description.
pub const KERNEL_NAME: &str = "cobotsense_f32_4x8";

static USE_OURS: AtomicBool = AtomicBool::new(true);

/// Whether models optimised from now on run their products with our kernel (the default) or tract's.
pub fn use_ours(ours: bool) {
    USE_OURS.store(ours, Ordering::Relaxed);
}

/// Makes sure the linker keeps the registrations (wasm-ld drops an object nothing references, and
/// inventory's entries with it).
pub(crate) fn link() {
    std::hint::black_box((run_tile as *const (), preferred as *const ()));
}

fn make() -> Box<dyn MatMatMul> {
    let mut kernel = DynKernel::<ROWS, COLS, f32>::new(
        KERNEL_NAME,
        run_tile,
        f32::packing(ROWS).align(16),
        f32::packing(COLS).align(16),
    );
    kernel.arch = Some(Arch::Wasm32Simd128);
    kernel.mmm()
}

inventory::submit! { MmmRoutine { make } }

/// Our tier's answer: our kernel for every f32 matrix product (n > 1, or not known yet); no opinion (tract's
/// wasm tier answers) for matrix-vector products, other types, or after `use_ours(false)`.
fn preferred(_isa: &IsaSet, dt: DatumType, query: &Query, _suitable: &[Suitable]) -> Option<&'static str> {
    if !USE_OURS.load(Ordering::Relaxed) || dt != f32::datum_type() || query.n == Some(1) {
        return None;
    }
    Some(KERNEL_NAME)
}

inventory::submit! {
    MmmTier {
        arch: Some(Arch::Wasm32Simd128),
        // tract's own wasm tier is at 1: asked first, and where we have no opinion it answers.
        precedence: 2,
        name: "cobotsense-wasm-simd128",
        applies: |_| true,
        preferred,
    }
}

/// The element-wise operations tract fuses into a product.
#[derive(Clone, Copy)]
enum Bin {
    Min,
    Max,
    Add,
    Mul,
    Sub,
}

impl Bin {
    #[inline(always)]
    fn apply(self, a: v128, b: v128) -> v128 {
        match self {
            Bin::Min => f32x4_min(a, b),
            Bin::Max => f32x4_max(a, b),
            Bin::Add => f32x4_add(a, b),
            Bin::Mul => f32x4_mul(a, b),
            Bin::Sub => f32x4_sub(a, b),
        }
    }

    /// `op(operand, acc)`, or `op(acc, operand)` when not `operand_first` (tract's `*SubF` order).
    #[inline(always)]
    fn combine(self, operand: v128, acc: v128, operand_first: bool) -> v128 {
        if operand_first {
            self.apply(operand, acc)
        } else {
            self.apply(acc, operand)
        }
    }
}

/// A 4 x 8 tile of accumulators, row `r` in `lo[r]` (columns 0-3) and `hi[r]` (columns 4-7).
struct Tile {
    lo: [v128; ROWS],
    hi: [v128; ROWS],
}

impl Tile {
    #[inline(always)]
    fn zero() -> Self {
        Tile {
            lo: [f32x4_splat(0.0); ROWS],
            hi: [f32x4_splat(0.0); ROWS],
        }
    }

    /// `acc = f(acc)` for every accumulator.
    #[inline(always)]
    fn each(&mut self, f: impl Fn(v128) -> v128) {
        for r in 0..ROWS {
            self.lo[r] = f(self.lo[r]);
            self.hi[r] = f(self.hi[r]);
        }
    }

    /// `acc = op(s, acc)` (`operand_first`) or `op(acc, s)`, one `s` for every accumulator.
    #[inline(always)]
    fn with_scalar(&mut self, s: f32, op: Bin, operand_first: bool) {
        let s = f32x4_splat(s);
        self.each(|acc| op.combine(s, acc, operand_first));
    }

    /// Per-row operand: row `r` against `values[r]`.
    #[inline(always)]
    unsafe fn with_rows(&mut self, values: *const f32, op: Bin, operand_first: bool) {
        for r in 0..ROWS {
            // SAFETY: the caller passes `values` valid for ROWS reads (tract's per-row operand).
            let s = f32x4_splat(unsafe { *values.add(r) });
            self.lo[r] = op.combine(s, self.lo[r], operand_first);
            self.hi[r] = op.combine(s, self.hi[r], operand_first);
        }
    }

    /// Per-column operand: column `c` against `values[c]`.
    #[inline(always)]
    unsafe fn with_cols(&mut self, values: *const f32, op: Bin, operand_first: bool) {
        // SAFETY: the caller passes `values` valid for 8 reads (tract's per-column operand); v128 loads
        // need no alignment.
        let (lo, hi) = unsafe {
            (
                v128_load(values as *const v128),
                v128_load(values.add(4) as *const v128),
            )
        };
        for r in 0..ROWS {
            self.lo[r] = op.combine(lo, self.lo[r], operand_first);
            self.hi[r] = op.combine(hi, self.hi[r], operand_first);
        }
    }

    /// `acc += row · (lo, hi)`, the rank-1 update: row `r`'s value splatted by `row(r)`, the 8 columns'
    /// in `lo` and `hi` (multiply, then add: no fused multiply-add, as tract's reference).
    #[inline(always)]
    fn add_outer(&mut self, row: impl Fn(usize) -> v128, lo: v128, hi: v128) {
        for r in 0..ROWS {
            let s = row(r);
            self.lo[r] = f32x4_add(self.lo[r], f32x4_mul(s, lo));
            self.hi[r] = f32x4_add(self.hi[r], f32x4_mul(s, hi));
        }
    }

    /// `acc += A·B` over `k`: A packed `[k][ROWS]`, B packed `[k][8]`.
    #[inline(always)]
    unsafe fn add_mat_mul(&mut self, k: usize, a: *const f32, b: *const f32) {
        for i in 0..k {
            // SAFETY: the caller passes A valid for k·ROWS reads and B for k·8 (tract's packed
            // panels); v128 loads need no alignment.
            unsafe {
                let a = a.add(ROWS * i);
                self.add_outer(
                    |r| v128_load32_splat(a.add(r) as *const u32),
                    v128_load(b.add(COLS * i) as *const v128),
                    v128_load(b.add(COLS * i + 4) as *const v128),
                );
            }
        }
    }

    /// Adds a tile of another matrix laid out like C (tract's `AddUnicast`) to the accumulators.
    #[inline(always)]
    unsafe fn add_tile(&mut self, tile: &OutputStoreKer) {
        // SAFETY: the caller passes a tile whose pointer and strides address ROWS x 8 readable f32s.
        unsafe {
            for r in 0..ROWS {
                let row = tile.ptr.offset(tile.row_byte_stride * r as isize);
                let (lo, hi) = if tile.col_byte_stride == 4 {
                    (
                        v128_load(row as *const v128),
                        v128_load(row.add(16) as *const v128),
                    )
                } else {
                    let at = |c: isize| *(row.offset(tile.col_byte_stride * c) as *const f32);
                    (
                        f32x4(at(0), at(1), at(2), at(3)),
                        f32x4(at(4), at(5), at(6), at(7)),
                    )
                };
                self.lo[r] = f32x4_add(self.lo[r], lo);
                self.hi[r] = f32x4_add(self.hi[r], hi);
            }
        }
    }

    /// Writes the tile to C: rows `row_byte_stride` apart, columns `col_byte_stride` apart.
    #[inline(always)]
    unsafe fn store(&self, tile: &OutputStoreKer) {
        // SAFETY: the caller passes a tile whose pointer and strides address ROWS x 8 writable f32s.
        unsafe {
            if tile.col_byte_stride == 4 {
                for r in 0..ROWS {
                    let row = tile.ptr.offset(tile.row_byte_stride * r as isize);
                    v128_store(row as *mut v128, self.lo[r]);
                    v128_store(row.add(16) as *mut v128, self.hi[r]);
                }
            } else if tile.row_byte_stride == 4 {
                // Column-contiguous C: transpose each 4x4 half and store it a column at a time.
                for (half, offset) in [(&self.lo, 0isize), (&self.hi, 4)] {
                    let t0 = i32x4_shuffle::<0, 4, 1, 5>(half[0], half[1]);
                    let t1 = i32x4_shuffle::<0, 4, 1, 5>(half[2], half[3]);
                    let t2 = i32x4_shuffle::<2, 6, 3, 7>(half[0], half[1]);
                    let t3 = i32x4_shuffle::<2, 6, 3, 7>(half[2], half[3]);
                    let columns = [
                        i32x4_shuffle::<0, 1, 4, 5>(t0, t1),
                        i32x4_shuffle::<2, 3, 6, 7>(t0, t1),
                        i32x4_shuffle::<0, 1, 4, 5>(t2, t3),
                        i32x4_shuffle::<2, 3, 6, 7>(t2, t3),
                    ];
                    for (c, column) in columns.into_iter().enumerate() {
                        let at = tile.ptr.offset(tile.col_byte_stride * (offset + c as isize));
                        v128_store(at as *mut v128, column);
                    }
                }
            } else {
                for r in 0..ROWS {
                    let row = tile.ptr.offset(tile.row_byte_stride * r as isize);
                    let put = |c: isize, v: f32| *(row.offset(tile.col_byte_stride * c) as *mut f32) = v;
                    let (lo, hi) = (self.lo[r], self.hi[r]);
                    put(0, f32x4_extract_lane::<0>(lo));
                    put(1, f32x4_extract_lane::<1>(lo));
                    put(2, f32x4_extract_lane::<2>(lo));
                    put(3, f32x4_extract_lane::<3>(lo));
                    put(4, f32x4_extract_lane::<0>(hi));
                    put(5, f32x4_extract_lane::<1>(hi));
                    put(6, f32x4_extract_lane::<2>(hi));
                    put(7, f32x4_extract_lane::<3>(hi));
                }
            }
        }
    }
}

/// Runs tract's fused-op list for one 4 x 8 tile of C, as tract calls a kernel: returns 0 when done,
/// 1 for a tile of C that is not f32 (tract then fails with "Kernel ... returned error 1").
///
/// # Safety
/// Every pointer in `ops` must be valid for the tile it describes, as tract's scratch space makes them.
pub unsafe fn run_tile(ops: &[FusedKerSpec<f32>]) -> isize {
    use FusedKerSpec as S;
    let mut t = Tile::zero();
    for op in ops {
        // SAFETY: every pointer in `ops` is valid for its tile (this function's contract), which is
        // what each step below reads or writes.
        unsafe {
            match *op {
                S::Done => break,
                S::Clear => t = Tile::zero(),
                S::LoadTile(_cols, rows) => {
                    for r in 0..ROWS {
                        t.lo[r] = v128_load(rows.add(COLS * r) as *const v128);
                        t.hi[r] = v128_load(rows.add(COLS * r + 4) as *const v128);
                    }
                }
                S::ScalarMin(s) => t.with_scalar(s, Bin::Min, true),
                S::ScalarMax(s) => t.with_scalar(s, Bin::Max, true),
                S::ScalarAdd(s) => t.with_scalar(s, Bin::Add, true),
                S::ScalarMul(s) => t.with_scalar(s, Bin::Mul, true),
                S::ScalarSub(s) => t.with_scalar(s, Bin::Sub, true),
                S::ScalarSubF(s) => t.with_scalar(s, Bin::Sub, false),
                S::LeakyRelu(alpha) => {
                    let alpha = f32x4_splat(alpha);
                    let zero = f32x4_splat(0.0);
                    t.each(|acc| v128_bitselect(acc, f32x4_mul(alpha, acc), f32x4_gt(acc, zero)));
                }
                S::PerRowMin(v) => t.with_rows(v, Bin::Min, true),
                S::PerRowMax(v) => t.with_rows(v, Bin::Max, true),
                S::PerRowAdd(v) => t.with_rows(v, Bin::Add, true),
                S::PerRowMul(v) => t.with_rows(v, Bin::Mul, true),
                S::PerRowSub(v) => t.with_rows(v, Bin::Sub, true),
                S::PerRowSubF(v) => t.with_rows(v, Bin::Sub, false),
                S::PerColMin(v) => t.with_cols(v, Bin::Min, true),
                S::PerColMax(v) => t.with_cols(v, Bin::Max, true),
                S::PerColAdd(v) => t.with_cols(v, Bin::Add, true),
                S::PerColMul(v) => t.with_cols(v, Bin::Mul, true),
                S::PerColSub(v) => t.with_cols(v, Bin::Sub, true),
                S::PerColSubF(v) => t.with_cols(v, Bin::Sub, false),
                S::QScale(shift, policy, mult) => {
                    let scale = tract_linalg::Scaler::from_fuse_params(shift, policy, mult).scale;
                    t.with_scalar(scale, Bin::Mul, true)
                }
                S::RoundingShiftRight(shift, _) => t.with_scalar(2f32.powi(-(shift as i32)), Bin::Mul, true),
                S::ShiftLeft(shift) => t.with_scalar(2f32.powi(shift as i32), Bin::Mul, true),
                S::AddUnicast(tile) if tile.item_size != 4 => return 1,
                S::AddUnicast(tile) => t.add_tile(&tile),
                S::AddRowColProducts(rows, cols) => t.add_outer(
                    |r| f32x4_splat(*rows.add(r)),
                    v128_load(cols as *const v128),
                    v128_load(cols.add(4) as *const v128),
                ),
                S::Store(tile) if tile.item_size != 4 => return 1,
                S::Store(tile) => t.store(&tile),
                S::AddMatMul {
                    k,
                    pa,
                    pb,
                    packing: _,
                } => t.add_mat_mul(k, pa as *const f32, pb as *const f32),
            }
        }
    }
    0
}
