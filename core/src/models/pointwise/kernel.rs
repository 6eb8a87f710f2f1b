//! The arithmetic of a 1x1 convolution, `out[o][p] = clip(bias[o] + sum_i weight[o][i] * x[i][p])`,
//! input and output each channels-first (`[channels][pixels]`, planes) or channels-last
//! (`[pixels][channels]`), the same on each ISA: x86-64 with AVX2 + FMA ([`super::avx2`]) and wasm32
//! with SIMD128 ([`super::simd128`]), each giving its tile: `TILE_ROWS` broadcast values by
//! `TILE_COLS` vector lanes, summed over the input channels, stored with bias and clip (what the tiles
//! share: [`super::tile`]).
//!
//! The tile lies along the output: into channels-first output its rows are output channels and its
//! lanes pixels, into channels-last output its rows are pixels and its lanes output channels, so that
//! each row of a tile is stored with whole-vector stores straight into the output. The weights are
//! packed once when the op is made, in groups of as many output channels as the tile has along them
//! (`[group][inputs][width]`, zeros past the last channel). Each chunk of pixels is copied once into
//! panels of the tile's pixels x all input channels (`[inputs][width]`, zeros past the last pixel; a
//! plain copy from channels-first input, a transposing one from channels-last), and every group of
//! weights then sweeps the chunk's panels. Chunks are sized so that their panels stay in the L2 cache.

use std::mem::MaybeUninit;

#[cfg(target_arch = "x86_64")]
use super::avx2 as isa;
#[cfg(target_arch = "wasm32")]
use super::simd128 as isa;
use super::tile::{Bias, TileDst};
use crate::models::depthwise::Clip;
pub use crate::models::depthwise::Layout;
use crate::models::kernels::as_uninit;

/// Broadcast values per tile (output channels, or pixels into channels-last output).
pub(crate) const TILE_ROWS: usize = isa::TILE_ROWS;
/// Vector lanes per tile (pixels, or output channels into channels-last output).
pub(crate) const TILE_COLS: usize = isa::TILE_COLS;
/// Bytes of input (all channels of a chunk of pixels) swept by every group of weights in turn: half
/// a 512 KB L2.
const CACHE_BLOCK_BYTES: usize = 256 * 1024;
/// Most pixels in a chunk.
const MAX_CHUNK: usize = 4096;

/// The layouts of a 1x1 convolution's input and output.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Layouts {
    pub input: Layout,
    pub output: Layout,
}

impl Layouts {
    /// Input and output channels-first.
    pub const CHANNELS_FIRST: Self = Self {
        input: Layout::ChannelsFirst,
        output: Layout::ChannelsFirst,
    };
}

/// A 1x1 convolution ready to run: `inputs` channels in, `outputs` out, weights packed for its output
/// layout.
#[derive(Debug, Clone, PartialEq)]
pub struct Pointwise {
    inputs: usize,
    outputs: usize,
    layouts: Layouts,
    /// `[outputs.div_ceil(group)][inputs][group]`, `group` the tile's extent along the output channels.
    packed: Vec<f32>,
    /// One per output channel, then zeros to a whole group.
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
    /// `weights` is `[outputs][inputs]`, `bias` one per output channel; input and output channels-first.
    pub fn new(
        inputs: usize,
        outputs: usize,
        weights: &[f32],
        bias: &[f32],
        clip: Clip,
    ) -> Result<Self, PointwiseError> {
        Self::with_layouts(inputs, outputs, weights, bias, clip, Layouts::CHANNELS_FIRST)
    }

    /// [`Pointwise::new`] reading and writing the given layouts.
    pub fn with_layouts(
        inputs: usize,
        outputs: usize,
        weights: &[f32],
        bias: &[f32],
        clip: Clip,
        layouts: Layouts,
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
        let (group, _) = extents(layouts.output);
        let groups = outputs.div_ceil(group);
        let mut packed = vec![0.0; groups * inputs * group];
        for (o, row) in weights.chunks_exact(inputs).enumerate() {
            for (i, &weight) in row.iter().enumerate() {
                packed[((o / group) * inputs + i) * group + o % group] = weight;
            }
        }
        let mut bias = bias.to_vec();
        bias.resize(groups * group, 0.0);
        Ok(Self {
            inputs,
            outputs,
            layouts,
            packed,
            bias,
            clip,
        })
    }

    /// The layouts of the input and the output.
    pub fn layouts(&self) -> Layouts {
        self.layouts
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
        isa::supported()
    }

    /// Convolves `x` (`[inputs][pixels]`, or `[pixels][inputs]` channels-last) into `out`
    /// (`[outputs][pixels]`, or `[pixels][outputs]`). `None` when the lengths do not fit or the CPU
    /// lacks the ISA's instructions ([`Pointwise::supported`]).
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
        // SAFETY: the CPU has the ISA's instructions (`supported`, just above).
        unsafe { self.sweep_compiled(x, out, pixels) };
        Some(())
    }

    /// [`Pointwise::sweep`] compiled for AVX2 + FMA.
    ///
    /// # Safety
    /// The CPU has AVX2 and FMA ([`isa::supported`]).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn sweep_compiled(&self, x: &[f32], out: &mut [MaybeUninit<f32>], pixels: usize) {
        // SAFETY: this function's contract.
        unsafe { self.sweep(x, out, pixels) }
    }

    /// [`Pointwise::sweep`]: the build has SIMD128.
    ///
    /// # Safety
    /// None beyond [`Pointwise::sweep`]'s, which the build's SIMD128 meets.
    #[cfg(target_arch = "wasm32")]
    unsafe fn sweep_compiled(&self, x: &[f32], out: &mut [MaybeUninit<f32>], pixels: usize) {
        // SAFETY: the build has SIMD128.
        unsafe { self.sweep(x, out, pixels) }
    }

    /// The whole convolution, `x` holding `pixels` of every input channel: inlined into
    /// [`Pointwise::sweep_compiled`], which compiles it for the ISA's instructions.
    ///
    /// # Safety
    /// The CPU has the ISA's instructions ([`isa::supported`]).
    #[inline(always)]
    unsafe fn sweep(&self, x: &[f32], out: &mut [MaybeUninit<f32>], pixels: usize) {
        let (group, width) = extents(self.layouts.output);
        let panel = self.inputs * width;
        let chunk = (CACHE_BLOCK_BYTES / (panel * 4)).clamp(1, MAX_CHUNK / width) * width;
        let mut panels = vec![0.0; chunk.min(pixels.next_multiple_of(width)) * self.inputs];
        for start in (0..pixels).step_by(chunk) {
            let count = (pixels.min(start + chunk) - start).div_ceil(width);
            for (q, dst) in panels.chunks_exact_mut(panel).take(count).enumerate() {
                self.fill_panel(dst, x, pixels, start + q * width, width);
            }
            let weights = self.packed.chunks_exact(self.inputs * group);
            for (g, (weights, bias)) in weights.zip(self.bias.chunks_exact(group)).enumerate() {
                let first = g * group;
                let channels = group.min(self.outputs - first);
                for (q, block) in panels.chunks_exact(panel).take(count).enumerate() {
                    let p = start + q * width;
                    let cols = width.min(pixels - p);
                    // Along the output: channels-first, the tile's rows are its weights' channels and
                    // its lanes the panel's pixels; channels-last the other way round. One call of
                    // each tile function, so that each is inlined.
                    let (rows, lanes, bias, dst) = match self.layouts.output {
                        Layout::ChannelsFirst => {
                            let rows = &mut out[first * pixels..(first + channels) * pixels];
                            let dst = TileDst {
                                rows,
                                stride: pixels,
                                at: p,
                                cols,
                            };
                            (weights, block, Bias::PerRow(bias), dst)
                        }
                        Layout::ChannelsLast => {
                            let rows = &mut out[p * self.outputs..(p + cols) * self.outputs];
                            let dst = TileDst {
                                rows,
                                stride: self.outputs,
                                at: first,
                                cols: channels,
                            };
                            (block, weights, Bias::PerLane(bias), dst)
                        }
                    };
                    #[cfg_attr(
                        target_arch = "wasm32",
                        allow(unused_unsafe, reason = "SIMD128's tile functions are safe: the build has it")
                    )]
                    // SAFETY: the CPU has the ISA's instructions (this function's contract).
                    unsafe {
                        isa::store(&isa::accumulate(rows, lanes), bias, self.clip, dst)
                    };
                }
            }
        }
    }

    /// Copies pixels `p .. p + width` of every input channel into one panel (`[inputs][width]`), zeros
    /// past the last pixel.
    #[inline(always)]
    fn fill_panel(&self, panel: &mut [f32], x: &[f32], pixels: usize, p: usize, width: usize) {
        let cols = width.min(pixels - p);
        match self.layouts.input {
            Layout::ChannelsFirst => {
                for (i, row) in panel.chunks_exact_mut(width).enumerate() {
                    row[..cols].copy_from_slice(&x[i * pixels + p..i * pixels + p + cols]);
                    row[cols..].fill(0.0);
                }
            }
            Layout::ChannelsLast => {
                if cols < width {
                    panel.fill(0.0);
                }
                let pixel_runs = x[p * self.inputs..(p + cols) * self.inputs].chunks_exact(self.inputs);
                for (c, channels) in pixel_runs.enumerate() {
                    for (row, &value) in panel.chunks_exact_mut(width).zip(channels) {
                        row[c] = value;
                    }
                }
            }
        }
    }
}

/// The tile's extents into an output of this layout: along the output channels (a group of packed
/// weights), along the pixels (a panel).
fn extents(output: Layout) -> (usize, usize) {
    match output {
        Layout::ChannelsFirst => (TILE_ROWS, TILE_COLS),
        Layout::ChannelsLast => (TILE_COLS, TILE_ROWS),
    }
}
