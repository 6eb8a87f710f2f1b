//! The arithmetic of a 1x1 convolution on channels-first planes, `out[o][p] = clip(bias[o] + sum_i
//! weight[o][i] * x[i][p])`, for x86-64 with AVX2 and FMA.
//!
//! Each chunk of pixels is copied once into panels of 16 pixels x all input channels (contiguous, the
//! last padded with zeros), which every tile of weights then sweeps: a 6 x 16 tile (six output channels, two vectors of pixels: 12 accumulators)
//! loads two vectors of one input row per step and broadcasts six weights, which are packed once when
//! the op is made (`[tile][i][6]`, zeros past the last channel). Bias and clip are applied as the
//! tile is stored. Pixels go in chunks whose input block stays in the L2 cache while every tile of
//! weights sweeps it.

use std::arch::x86_64::*;
use std::mem::MaybeUninit;

use crate::models::depthwise::Clip;
use crate::models::kernels::as_uninit;

/// Output channels per tile.
pub(crate) const TILE_ROWS: usize = 6;
/// Pixels per tile: two AVX vectors.
pub(crate) const TILE_COLS: usize = 16;
/// Bytes of input (all channels of a chunk of pixels) swept by every tile of weights in turn: half
/// a 512 KB L2.
const CACHE_BLOCK_BYTES: usize = 256 * 1024;
/// Most pixels in a chunk.
const MAX_CHUNK: usize = 4096;

/// A 1x1 convolution ready to run: `inputs` channels in, `outputs` out, weights packed by tile.
#[derive(Debug, Clone, PartialEq)]
pub struct Pointwise {
    inputs: usize,
    outputs: usize,
    /// `[outputs.div_ceil(6)][inputs][6]`.
    packed: Vec<f32>,
    /// One per output channel, then zeros to a whole tile.
    bias: Vec<f32>,
    clip: Clip,
}

/// Why weights do not make a 1x1 convolution.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum PointwiseError {
    #[error("a 1x1 convolution needs at least one input and one output channel")]
    Empty,
    #[error("{found} weights for {outputs} x {inputs} channels")]
    Weights {
        found: usize,
        outputs: usize,
        inputs: usize,
    },
    #[error("{found} biases for {outputs} output channels")]
    Bias { found: usize, outputs: usize },
}

impl Pointwise {
    /// `weights` is `[outputs][inputs]`, `bias` one per output channel.
    pub fn new(
        inputs: usize,
        outputs: usize,
        weights: &[f32],
        bias: &[f32],
        clip: Clip,
    ) -> Result<Self, PointwiseError> {
        if inputs == 0 || outputs == 0 {
            return Err(PointwiseError::Empty);
        }
        if weights.len() != inputs * outputs {
            return Err(PointwiseError::Weights {
                found: weights.len(),
                outputs,
                inputs,
            });
        }
        if bias.len() != outputs {
            return Err(PointwiseError::Bias {
                found: bias.len(),
                outputs,
            });
        }
        let tiles = outputs.div_ceil(TILE_ROWS);
        let mut packed = vec![0.0; tiles * inputs * TILE_ROWS];
        for o in 0..outputs {
            let (tile, row) = (o / TILE_ROWS, o % TILE_ROWS);
            for i in 0..inputs {
                packed[(tile * inputs + i) * TILE_ROWS + row] = weights[o * inputs + i];
            }
        }
        let mut bias = bias.to_vec();
        bias.resize(tiles * TILE_ROWS, 0.0);
        Ok(Self {
            inputs,
            outputs,
            packed,
            bias,
            clip,
        })
    }

    pub(crate) fn inputs(&self) -> usize {
        self.inputs
    }

    pub(crate) fn outputs(&self) -> usize {
        self.outputs
    }

    pub(crate) fn clip(&self) -> Clip {
        self.clip
    }

    /// Whether this CPU runs [`Pointwise::run`].
    pub fn supported() -> bool {
        crate::models::kernels::avx2_fma()
    }

    /// Convolves `x` (`[inputs][pixels]`) into `out` (`[outputs][pixels]`). `None` when the lengths do
    /// not fit or the CPU lacks AVX2 or FMA ([`Pointwise::supported`]).
    pub fn run(&self, x: &[f32], out: &mut [f32]) -> Option<()> {
        self.run_into(x, as_uninit(out))
    }

    /// [`Pointwise::run`] into memory not yet written: when it answers `Some`, every value of `out` has
    /// been written.
    pub(crate) fn run_into(&self, x: &[f32], out: &mut [MaybeUninit<f32>]) -> Option<()> {
        let pixels = x.len() / self.inputs;
        if x.len() != pixels * self.inputs || out.len() != pixels * self.outputs || !Self::supported() {
            return None;
        }
        // SAFETY: the CPU has AVX2 and FMA (`supported`, just above).
        unsafe { self.run_avx2_fma(x, out, pixels) };
        Some(())
    }

    #[target_feature(enable = "avx2,fma")]
    fn run_avx2_fma(&self, x: &[f32], out: &mut [MaybeUninit<f32>], pixels: usize) {
        let tiles = self.outputs.div_ceil(TILE_ROWS);
        let panel = self.inputs * TILE_COLS;
        // Pixels in chunks whose panels fit the L2 cache; per chunk every tile of weights sweeps them,
        // writing six long runs of output.
        let chunk = (CACHE_BLOCK_BYTES / (panel * 4)).clamp(1, MAX_CHUNK / TILE_COLS) * TILE_COLS;
        let mut panels = vec![0.0; chunk.min(pixels.next_multiple_of(TILE_COLS)) * self.inputs];
        for start in (0..pixels).step_by(chunk) {
            let end = pixels.min(start + chunk);
            let count = (end - start).div_ceil(TILE_COLS);
            for (q, dst) in panels.chunks_exact_mut(panel).take(count).enumerate() {
                let p = start + q * TILE_COLS;
                let cols = TILE_COLS.min(pixels - p);
                for (i, row) in dst.chunks_exact_mut(TILE_COLS).enumerate() {
                    row[..cols].copy_from_slice(&x[i * pixels + p..i * pixels + p + cols]);
                    row[cols..].fill(0.0);
                }
            }
            for tile in 0..tiles {
                for (q, block) in panels.chunks_exact(panel).take(count).enumerate() {
                    let p = start + q * TILE_COLS;
                    let cols = TILE_COLS.min(pixels - p);
                    self.store(&self.accumulate(block, tile), out, pixels, tile, p, cols);
                }
            }
        }
    }

    /// The sums of output channels `6 * tile ..` over one panel of 16 pixels (`[inputs][16]`).
    #[target_feature(enable = "avx2,fma")]
    fn accumulate(&self, block: &[f32], tile: usize) -> Tile {
        let weights = &self.packed[tile * self.inputs * TILE_ROWS..(tile + 1) * self.inputs * TILE_ROWS];
        let mut acc = [[_mm256_setzero_ps(); 2]; TILE_ROWS];
        for (w, row) in weights.chunks_exact(TILE_ROWS).zip(block.chunks_exact(TILE_COLS)) {
            // SAFETY: `row` holds 16 floats: two unaligned loads of 8.
            let (x0, x1) = unsafe {
                (
                    _mm256_loadu_ps(row.as_ptr()),
                    _mm256_loadu_ps(row.as_ptr().add(8)),
                )
            };
            for (a, &weight) in acc.iter_mut().zip(w) {
                let weight = _mm256_set1_ps(weight);
                a[0] = _mm256_fmadd_ps(weight, x0, a[0]);
                a[1] = _mm256_fmadd_ps(weight, x1, a[1]);
            }
        }
        acc
    }

    /// Writes a tile's sums plus bias, clipped, to pixels `p .. p + cols` of its output channels.
    #[target_feature(enable = "avx2,fma")]
    fn store(
        &self,
        acc: &Tile,
        out: &mut [MaybeUninit<f32>],
        pixels: usize,
        tile: usize,
        p: usize,
        cols: usize,
    ) {
        let (lo, hi) = (_mm256_set1_ps(self.clip.lo), _mm256_set1_ps(self.clip.hi));
        let first = tile * TILE_ROWS;
        let rows = TILE_ROWS.min(self.outputs - first);
        for (r, a) in acc.iter().enumerate().take(rows) {
            let bias = _mm256_set1_ps(self.bias[first + r]);
            let [left, right] = a.map(|sum| _mm256_min_ps(_mm256_max_ps(_mm256_add_ps(sum, bias), lo), hi));
            let start = (first + r) * pixels + p;
            let dst = &mut out[start..start + cols];
            if cols == TILE_COLS {
                // SAFETY: `dst` holds 16 floats (`MaybeUninit<f32>` is laid out as `f32`): two unaligned
                // stores of 8, straight into the output.
                unsafe {
                    let to = dst.as_mut_ptr().cast::<f32>();
                    _mm256_storeu_ps(to, left);
                    _mm256_storeu_ps(to.add(8), right);
                }
            } else {
                // The last pixels of the plane: through a buffer, only the `cols` that exist.
                let mut values = [0.0f32; TILE_COLS];
                // SAFETY: `values` holds 16 floats: two unaligned stores of 8.
                unsafe {
                    _mm256_storeu_ps(values.as_mut_ptr(), left);
                    _mm256_storeu_ps(values.as_mut_ptr().add(8), right);
                }
                for (o, &v) in dst.iter_mut().zip(&values) {
                    o.write(v);
                }
            }
        }
    }
}

/// Six output channels by two vectors of pixels.
type Tile = [[__m256; 2]; TILE_ROWS];
