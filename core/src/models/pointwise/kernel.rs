//! The arithmetic of a 1x1 convolution, `out[o][p] = clip(bias[o] + sum_i weight[o][i] * x[i][p])`,
//! input and output each channels-first (`[channels][pixels]`, planes) or channels-last
//! (`[pixels][channels]`), the same on each ISA ([`Isa`]): x86-64 with AVX-512F ([`super::avx512`]) or
//! AVX2 + FMA ([`super::avx2`]), chosen at run time, and wasm32 with SIMD128 ([`super::simd128`]), each
//! giving its tile ([`TileIsa`]): `ROWS` broadcast values by `COLS` vector lanes, summed over the input
//! channels, stored with bias and clip (what the tiles share: [`super::tile`]).
//!
//! The tile lies along the output: into channels-first output its rows are output channels and its
//! lanes pixels, into channels-last output its rows are pixels and its lanes output channels, so that
//! each row of a tile is stored with whole-vector stores straight into the output. The weights are
//! packed once when the op is made, for one ISA's tile, in groups of as many output channels as the
//! tile has along them (`[group][inputs][width]`, zeros past the last channel). Each chunk of pixels is
//! copied once into panels of the tile's pixels x all input channels (`[inputs][width]`, zeros past the
//! last pixel; a plain copy from channels-first input, a transposing one from channels-last), and every
//! group of weights then sweeps the chunk's panels. Chunks are sized so that their panels stay in the L2
//! cache.

use std::mem::MaybeUninit;

#[cfg(target_arch = "wasm32")]
use super::simd128::Simd128;
use super::tile::{Bias, TileDst, TileIsa};
#[cfg(target_arch = "x86_64")]
use super::{avx2::Avx2, avx512::Avx512};
use crate::models::depthwise::Clip;
pub use crate::models::depthwise::Layout;
use crate::models::isa::Isa;
use crate::models::kernels::as_uninit;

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
/// layout and its ISA's tile.
#[derive(Debug, Clone, PartialEq)]
pub struct Pointwise {
    inputs: usize,
    outputs: usize,
    layouts: Layouts,
    isa: Isa,
    /// `[outputs.div_ceil(group)][inputs][group]`, `group` the tile's extent along the output channels.
    packed: Vec<f32>,
    /// One per output channel, then zeros to a whole group.
    bias: Vec<f32>,
    clip: Clip,
}

impl Isa {
    /// Its tile: broadcast values (rows) by vector lanes (columns).
    fn tile(self) -> (usize, usize) {
        match self {
            #[cfg(target_arch = "x86_64")]
            Isa::Avx512 => (Avx512::ROWS, Avx512::COLS),
            #[cfg(target_arch = "x86_64")]
            Isa::Avx2 => (Avx2::ROWS, Avx2::COLS),
            #[cfg(target_arch = "wasm32")]
            Isa::Simd128 => (Simd128::ROWS, Simd128::COLS),
        }
    }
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

    /// [`Pointwise::new`] reading and writing the given layouts, on the widest ISA this CPU has
    /// ([`Isa::best`]; where it has none, packed for the narrowest and [`Pointwise::run`] answers `None`).
    pub fn with_layouts(
        inputs: usize,
        outputs: usize,
        weights: &[f32],
        bias: &[f32],
        clip: Clip,
        layouts: Layouts,
    ) -> Result<Self, PointwiseError> {
        let narrowest = Isa::ALL[Isa::ALL.len() - 1];
        let isa = Isa::best().unwrap_or(narrowest);
        Self::with_isa(inputs, outputs, weights, bias, clip, layouts, isa)
    }

    /// [`Pointwise::with_layouts`] on the given ISA (packed for its tile; run only where the CPU has it).
    pub fn with_isa(
        inputs: usize,
        outputs: usize,
        weights: &[f32],
        bias: &[f32],
        clip: Clip,
        layouts: Layouts,
        isa: Isa,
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
        let (group, _) = extents(layouts.output, isa.tile());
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
            isa,
            packed,
            bias,
            clip,
        })
    }

    /// The same convolution reading and writing `layouts` (its weights packed again for them), on the
    /// same ISA.
    pub fn in_layouts(&self, layouts: Layouts) -> Result<Self, PointwiseError> {
        let (group, _) = extents(self.layouts.output, self.isa.tile());
        let weights: Vec<f32> = (0..self.outputs)
            .flat_map(|o| (0..self.inputs).map(move |i| ((o / group) * self.inputs + i) * group + o % group))
            .map(|at| self.packed[at])
            .collect();
        let bias = &self.bias[..self.outputs];
        Self::with_isa(
            self.inputs,
            self.outputs,
            &weights,
            bias,
            self.clip,
            layouts,
            self.isa,
        )
    }

    /// The layouts of the input and the output.
    pub fn layouts(&self) -> Layouts {
        self.layouts
    }

    /// The ISA it runs on.
    pub fn isa(&self) -> Isa {
        self.isa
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

    /// Whether this CPU has an ISA [`Pointwise::run`] runs on.
    pub fn supported() -> bool {
        Isa::best().is_some()
    }

    /// Convolves `x` (`[inputs][pixels]`, or `[pixels][inputs]` channels-last) into `out`
    /// (`[outputs][pixels]`, or `[pixels][outputs]`). `None` when the lengths do not fit or the CPU
    /// lacks its ISA's instructions.
    pub fn run(&self, x: &[f32], out: &mut [f32]) -> Option<()> {
        self.run_into(x, as_uninit(out))
    }

    /// [`Pointwise::run`] into memory not yet written: when it answers `Some`, every value of `out` has
    /// been written.
    pub(crate) fn run_into(&self, x: &[f32], out: &mut [MaybeUninit<f32>]) -> Option<()> {
        let pixels = x.len() / self.inputs;
        if x.len() != pixels * self.inputs || out.len() != pixels * self.outputs || !self.isa.supported() {
            return None;
        }
        match self.isa {
            #[cfg(target_arch = "x86_64")]
            // SAFETY: the CPU has AVX-512F (`supported`, just above).
            Isa::Avx512 => unsafe { self.sweep_avx512(x, out, pixels) },
            #[cfg(target_arch = "x86_64")]
            // SAFETY: the CPU has AVX2 and FMA (`supported`, just above).
            Isa::Avx2 => unsafe { self.sweep_avx2(x, out, pixels) },
            #[cfg(target_arch = "wasm32")]
            // SAFETY: the build has SIMD128.
            Isa::Simd128 => unsafe { self.sweep::<Simd128>(x, out, pixels) },
        }
        Some(())
    }

    /// [`Pointwise::sweep`] compiled for AVX-512F.
    ///
    /// # Safety
    /// The CPU has AVX-512F.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f")]
    unsafe fn sweep_avx512(&self, x: &[f32], out: &mut [MaybeUninit<f32>], pixels: usize) {
        // SAFETY: this function's contract.
        unsafe { self.sweep::<Avx512>(x, out, pixels) }
    }

    /// [`Pointwise::sweep`] compiled for AVX2 + FMA.
    ///
    /// # Safety
    /// The CPU has AVX2 and FMA.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn sweep_avx2(&self, x: &[f32], out: &mut [MaybeUninit<f32>], pixels: usize) {
        // SAFETY: this function's contract.
        unsafe { self.sweep::<Avx2>(x, out, pixels) }
    }

    /// The whole convolution on `T`'s tile (the one the weights were packed for), `x` holding `pixels`
    /// of every input channel: inlined into a function compiled for `T`'s instructions.
    ///
    /// # Safety
    /// The CPU has `T`'s instructions.
    #[inline(always)]
    unsafe fn sweep<T: TileIsa>(&self, x: &[f32], out: &mut [MaybeUninit<f32>], pixels: usize) {
        debug_assert_eq!(
            (T::ROWS, T::COLS),
            self.isa.tile(),
            "the weights are packed for another tile"
        );
        let (group, width) = extents(self.layouts.output, (T::ROWS, T::COLS));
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
                    // SAFETY: the CPU has `T`'s instructions (this function's contract).
                    unsafe { T::store(&T::accumulate(rows, lanes), bias, self.clip, dst) };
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

/// A `(rows, cols)` tile's extents into an output of this layout: along the output channels (a group
/// of packed weights), along the pixels (a panel).
fn extents(output: Layout, (rows, cols): (usize, usize)) -> (usize, usize) {
    match output {
        Layout::ChannelsFirst => (rows, cols),
        Layout::ChannelsLast => (cols, rows),
    }
}
