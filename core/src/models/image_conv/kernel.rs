//! The arithmetic of a convolution over an image of few channels, channels last (`[H, W, C_in]` in,
//! `[H', W', C_out]` out): the models' first layer, a 3x3 stride-2 convolution of the RGB image to 32
//! channels. Each output point is a vector over the output channels; every input value inside the
//! kernel's window is broadcast once and multiplies a row of weights (`[tap][C_in][C_out]`, reordered when
//! the op is made). Where the windows of 4 or 8 neighbouring points of a row lie inside the input,
//! they are summed together, two vectors of channels at a time, each row of weights loaded once for all
//! of them. Bias and clip fused; written over [`Simd`] and compiled per ISA (AVX-512F, AVX2 + FMA
//! natively, chosen when the op is made), as in `depthwise::kernel`.

use std::mem::MaybeUninit;

use crate::models::depthwise::{Clip, Geometry, Layout, WeightsError};
use crate::models::geometry::Taps;
use crate::models::isa::Isa;
use crate::models::kernels::{ImageKernel, as_uninit, run_images};
use crate::models::points::{self, PointKernel};
use crate::models::simd::Simd;

/// One convolution ready to run: geometry (`channels` the input's), weights, bias and clip.
#[derive(Debug, Clone, PartialEq)]
pub struct ImageConv {
    geometry: Geometry,
    outputs: usize,
    /// `[kh * kw][C_in][C_out]`.
    weights: Vec<f32>,
    bias: Vec<f32>,
    clip: Clip,
    /// What it runs on: [`Isa::best`] when it was made.
    isa: Option<Isa>,
}

impl ImageKernel for ImageConv {
    fn input_len(&self) -> usize {
        self.geometry.input_len()
    }

    fn output_len(&self) -> usize {
        ImageConv::output_len(self)
    }

    fn isa(&self) -> Option<Isa> {
        self.isa
    }

    #[inline(always)]
    unsafe fn convolve_images<S: Simd>(&self, input: &[f32], output: &mut [MaybeUninit<f32>]) {
        let images = input.chunks_exact(self.geometry.input_len());
        for (image, out) in images.zip(output.chunks_exact_mut(self.output_len())) {
            // SAFETY: the caller's contract: the CPU has `S`'s instructions.
            unsafe { points::sweep::<S, _>(self, image, out) };
        }
    }
}

impl ImageConv {
    /// `kernel` is ONNX's `[C_out, C_in, kh, kw]`, `bias` one per output channel; the geometry must be
    /// channels last.
    pub fn new(
        geometry: Geometry,
        outputs: usize,
        kernel: &[f32],
        bias: &[f32],
        clip: Clip,
    ) -> Result<Self, WeightsError> {
        let inputs = geometry.channels;
        let taps = geometry.kernel_hw[0] * geometry.kernel_hw[1];
        if geometry.layout != Layout::ChannelsLast {
            return Err(WeightsError::Layout {
                expected: Layout::ChannelsLast,
            });
        }
        if outputs == 0 {
            return Err(WeightsError::NoOutputs);
        }
        if kernel.len() != outputs * inputs * taps {
            return Err(WeightsError::Kernel {
                found: kernel.len(),
                channels: outputs * inputs,
                taps,
            });
        }
        if bias.len() != outputs {
            return Err(WeightsError::Bias {
                found: bias.len(),
                channels: outputs,
            });
        }
        let weights = (0..taps)
            .flat_map(|tap| {
                (0..inputs)
                    .flat_map(move |i| (0..outputs).map(move |o| kernel[(o * inputs + i) * taps + tap]))
            })
            .collect();
        Ok(Self {
            geometry,
            outputs,
            weights,
            bias: bias.to_vec(),
            clip,
            isa: Isa::best(),
        })
    }

    /// The same convolution on `isa` (`None`: the portable code) where the CPU has it, `None` where it
    /// has not: comparisons of the ISAs on one CPU (the tests check each).
    pub fn on_isa(mut self, isa: Option<Isa>) -> Option<Self> {
        if isa.is_some_and(|isa| !isa.supported()) {
            return None;
        }
        self.isa = isa;
        Some(self)
    }

    /// What it runs on (`None`: the portable code).
    pub fn isa(&self) -> Option<Isa> {
        self.isa
    }

    pub(crate) fn geometry(&self) -> &Geometry {
        &self.geometry
    }

    pub(crate) fn outputs(&self) -> usize {
        self.outputs
    }

    pub(crate) fn clip(&self) -> Clip {
        self.clip
    }

    /// Values in one image of the output.
    pub fn output_len(&self) -> usize {
        self.geometry.output_hw[0] * self.geometry.output_hw[1] * self.outputs
    }

    /// Convolves each image of `input` (a whole number of [`Geometry::input_len`]) into `output` (as
    /// many [`ImageConv::output_len`]). `None` when the lengths do not match.
    pub fn run(&self, input: &[f32], output: &mut [f32]) -> Option<()> {
        self.run_into(input, as_uninit(output))
    }

    /// [`ImageConv::run`] into memory not yet written: when it answers `Some`, every value of `output`
    /// has been written.
    pub(crate) fn run_into(&self, input: &[f32], output: &mut [MaybeUninit<f32>]) -> Option<()> {
        run_images(self, input, output)
    }
}

/// Each output point a run of output channels ([`points::sweep`]).
impl PointKernel for ImageConv {
    fn geometry(&self) -> &Geometry {
        &self.geometry
    }

    fn point_len(&self) -> usize {
        self.outputs
    }

    /// Output channels `o..o + N` of one output point.
    #[inline(always)]
    fn point_block<S: Simd, const N: usize>(
        &self,
        image: &[f32],
        taps: &Taps,
        o: usize,
        out_point: &mut [MaybeUninit<f32>],
    ) {
        let g = &self.geometry;
        let (inputs, outputs) = (g.channels, self.outputs);
        let [_, w] = g.input_hw;
        let [_, kw] = g.kernel_hw;
        let [pt, pl] = g.pad_before_hw;
        let mut acc = [0.0f32; N];
        acc.copy_from_slice(&self.bias[o..o + N]);
        for a in taps.rows.clone() {
            let iy = taps.origin[0] + a - pt;
            for b in taps.cols.clone() {
                let ix = taps.origin[1] + b - pl;
                let at = (iy * w + ix) * inputs;
                let values = &image[at..at + inputs];
                let tap = (a * kw + b) * inputs;
                for (i, &x) in values.iter().enumerate() {
                    let row = (tap + i) * outputs + o;
                    axpy::<S, N>(&mut acc, &self.weights[row..row + N], x);
                }
            }
        }
        for (out, &sum) in out_point[o..o + N].iter_mut().zip(&acc) {
            out.write(self.clip.apply(sum));
        }
    }

    /// Output channels `o..o + V * S::LANES` (`V` vectors) of the `P` output points from `(y, x)`
    /// along the row, whose windows lie inside the input's columns; `rows` are the kernel rows inside its
    /// rows. `points` starts at the first point's channels.
    ///
    /// # Safety
    /// The CPU has `S`'s instructions.
    #[inline(always)]
    unsafe fn points_block<S: Simd, const P: usize, const V: usize>(
        &self,
        image: &[f32],
        [y, x]: [usize; 2],
        rows: std::ops::Range<usize>,
        o: usize,
        points: &mut [MaybeUninit<f32>],
    ) {
        let g = &self.geometry;
        let (inputs, outputs) = (g.channels, self.outputs);
        let ([_, w], [_, kw], [sh, sw], [pt, pl]) = (g.input_hw, g.kernel_hw, g.stride_hw, g.pad_before_hw);
        // SAFETY: the caller's contract: the CPU has `S`'s instructions.
        let mut acc = [unsafe { points::load_vectors::<S, V>(&self.bias[o..]) }; P];
        for a in rows {
            let iy = y * sh + a - pt;
            for b in 0..kw {
                let tap = a * kw + b;
                // The first point's input values at this tap; the others follow `sw` points apart.
                let at = (iy * w + x * sw + b - pl) * inputs;
                let values = &image[at..at + ((P - 1) * sw + 1) * inputs];
                for i in 0..inputs {
                    let row = &self.weights[(tap * inputs + i) * outputs + o..];
                    // SAFETY: the caller's contract: the CPU has `S`'s instructions.
                    let weights = unsafe { points::load_vectors::<S, V>(row) };
                    for (p, sums) in acc.iter_mut().enumerate() {
                        // SAFETY: the caller's contract: the CPU has `S`'s instructions.
                        let value = unsafe { S::splat(values[p * sw * inputs + i]) };
                        for (sum, &weight) in sums.iter_mut().zip(&weights) {
                            // SAFETY: the caller's contract: the CPU has `S`'s instructions.
                            *sum = unsafe { S::madd(weight, value, *sum) };
                        }
                    }
                }
            }
        }
        let clip = [self.clip.lo, self.clip.hi];
        // SAFETY: the caller's contract: the CPU has `S`'s instructions.
        unsafe { points::store_points::<S, P, V>(&acc, clip, points, [outputs, o]) };
    }
}

/// `acc += weights * x` over `N` lanes, fixed-size so the compiler keeps `acc` in vector registers.
#[inline(always)]
fn axpy<S: Simd, const N: usize>(acc: &mut [f32; N], weights: &[f32], x: f32) {
    let weights = &weights[..N];
    for i in 0..N {
        acc[i] = S::madd_scalar(weights[i], x, acc[i]);
    }
}
