//! The arithmetic of a convolution over an image of few channels, channels last (`[H, W, C_in]` in,
//! `[H', W', C_out]` out): the models' first layer, a 3x3 stride-2 convolution of the RGB image to 32
//! channels. Each output point is a vector over the output channels; every input value inside the
//! kernel's window is broadcast once and multiplies a row of weights (`[tap][C_in][C_out]`, reordered when
//! the op is made). Bias and clip fused; AVX2 + FMA at run time natively, as in `depthwise::kernel`.

use std::mem::MaybeUninit;

use crate::models::depthwise::kernel::Taps;
use crate::models::depthwise::{Clip, Geometry, Layout, WeightsError};
use crate::models::kernels::{ImageKernel, as_uninit, madd, run_images};

/// Output channels per block (four AVX vectors).
const BLOCK: usize = 32;

/// One convolution ready to run: geometry (`channels` the input's), weights, bias and clip.
#[derive(Debug, Clone, PartialEq)]
pub struct ImageConv {
    geometry: Geometry,
    outputs: usize,
    /// `[kh * kw][C_in][C_out]`.
    weights: Vec<f32>,
    bias: Vec<f32>,
    clip: Clip,
}

impl ImageKernel for ImageConv {
    fn input_len(&self) -> usize {
        self.geometry.input_len()
    }

    fn output_len(&self) -> usize {
        ImageConv::output_len(self)
    }

    #[inline(always)]
    fn convolve_images<const FMA: bool>(&self, input: &[f32], output: &mut [MaybeUninit<f32>]) {
        let g = &self.geometry;
        let out_w = g.output_hw[1];
        for (image, out) in input
            .chunks_exact(g.input_len())
            .zip(output.chunks_exact_mut(self.output_len()))
        {
            for (point, out_point) in out.chunks_exact_mut(self.outputs).enumerate() {
                let taps = Taps::of(g, point / out_w, point % out_w);
                let mut o = 0;
                while o + BLOCK <= self.outputs {
                    self.block::<FMA, BLOCK>(image, &taps, o, out_point);
                    o += BLOCK;
                }
                while o + 8 <= self.outputs {
                    self.block::<FMA, 8>(image, &taps, o, out_point);
                    o += 8;
                }
                while o < self.outputs {
                    self.block::<FMA, 1>(image, &taps, o, out_point);
                    o += 1;
                }
            }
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
        })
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

    /// Output channels `o..o + N` of one output point.
    #[inline(always)]
    fn block<const FMA: bool, const N: usize>(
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
                    axpy::<FMA, N>(&mut acc, &self.weights[row..row + N], x);
                }
            }
        }
        for (out, &sum) in out_point[o..o + N].iter_mut().zip(&acc) {
            out.write(self.clip.apply(sum));
        }
    }
}

/// `acc += weights * x` over `N` lanes, fixed-size so the compiler keeps `acc` in vector registers.
#[inline(always)]
fn axpy<const FMA: bool, const N: usize>(acc: &mut [f32; N], weights: &[f32], x: f32) {
    let weights = &weights[..N];
    for i in 0..N {
        acc[i] = madd::<FMA>(weights[i], x, acc[i]);
    }
}
