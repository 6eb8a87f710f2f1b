//! The arithmetic of a 2-D depthwise convolution (one filter per channel) with the bias and a clip fused,
//! on plain slices: no tract here, so the property tests check it against a direct sum.
//!
//! Channels first (`[C, H, W]` planes, the models' layers after their first): each channel's zero-padded
//! plane is split into `stride x stride` phase planes (`phase[pr][pc][r][c] = padded[r*s + pr][c*s + pc]`),
//! so that at any stride every tap reads a run of one phase plane that moves one element per output.
//! The plane is then swept as one flat run of `(out_h - 1) * phase_w + out_w` outputs in blocks of four
//! vectors (accumulators that stay in registers over all taps, bias and clip applied before the one
//! store), then single vectors; the columns past `out_w` of each row are computed and dropped when the
//! rows are copied out. For the small planes of the late layers (7x7 with a 5x5 kernel) this keeps the
//! vector lanes full where a row-by-row sweep would run 7-wide rows with border cases.
//!
//! Channels last (`[H, W, C]`: the models' first depthwise layer, and the blocks' that
//! `models::channels_last` switches): each output point is vectors over the channels, only the taps inside
//! the input summed (no padding copy), 4-8 neighbouring points per block ([`points::sweep`]).
//!
//! The code is written over the vector operations of [`Simd`] and compiled per ISA (AVX-512F, AVX2 + FMA
//! natively, chosen when the op is made; portable elsewhere). With FMA it differs from tract's own
//! depthwise (multiply, then add, in another order) by float rounding only.

use std::mem::MaybeUninit;

use crate::models::geometry::Taps;
pub use crate::models::geometry::{Geometry, GeometryError, Layout};
use crate::models::isa::Isa;
use crate::models::kernels::{ImageKernel, as_uninit, run_images};
use crate::models::points::{self, PointKernel};
use crate::models::simd::{self, Simd};

/// Vectors summed per block in the channels-first sweep.
const BLOCK_VECTORS: usize = 4;
/// The most floats in a block of the channels-first sweep (four AVX-512 vectors): the zeros the phase
/// planes end with, so that the last block may read past the run.
const MAX_BLOCK: usize = BLOCK_VECTORS * 16;

/// What the output is clipped to after the bias: `min(max(x, lo), hi)` (ReLU6 is `[0, 6]`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Clip {
    pub lo: f32,
    pub hi: f32,
}

impl Clip {
    /// No clip at all.
    pub const NONE: Self = Self {
        lo: f32::NEG_INFINITY,
        hi: f32::INFINITY,
    };

    /// This clip followed by `max(x, value)`.
    pub(crate) fn then_max(self, value: f32) -> Self {
        Self {
            lo: self.lo.max(value),
            hi: self.hi.max(value),
        }
    }

    /// This clip followed by `min(x, value)`.
    pub(crate) fn then_min(self, value: f32) -> Self {
        Self {
            lo: self.lo,
            hi: self.hi.min(value),
        }
    }

    /// `min(max(x, lo), hi)`.
    #[inline(always)]
    pub(crate) fn apply(self, x: f32) -> f32 {
        x.max(self.lo).min(self.hi)
    }
}

/// Why weights do not fit a geometry.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum WeightsError {
    #[error("{found} kernel weights for {channels} channels of {taps} taps")]
    Kernel {
        found: usize,
        channels: usize,
        taps: usize,
    },
    #[error("{found} biases for {channels} channels")]
    Bias { found: usize, channels: usize },
    #[error("this convolution needs a {expected:?} geometry")]
    Layout { expected: Layout },
    #[error("a convolution needs at least one output channel")]
    NoOutputs,
}

/// One depthwise convolution ready to run: its geometry, weights in the order its sweep reads them,
/// bias and clip.
#[derive(Debug, Clone, PartialEq)]
pub struct Depthwise {
    geometry: Geometry,
    /// Channels first: `[C][kh * kw]`; channels last: `[kh * kw][C]`.
    weights: Vec<f32>,
    bias: Vec<f32>,
    clip: Clip,
    /// What it runs on: [`Isa::best`] when it was made.
    isa: Option<Isa>,
}

impl ImageKernel for Depthwise {
    fn input_len(&self) -> usize {
        self.geometry.input_len()
    }

    fn output_len(&self) -> usize {
        self.geometry.output_len()
    }

    fn isa(&self) -> Option<Isa> {
        self.isa
    }

    #[inline(always)]
    unsafe fn convolve_images<S: Simd>(&self, input: &[f32], output: &mut [MaybeUninit<f32>]) {
        let inputs = input.chunks_exact(self.geometry.input_len());
        let outputs = output.chunks_exact_mut(self.geometry.output_len());
        match self.geometry.layout {
            Layout::ChannelsFirst => {
                let mut phases = PhasePlanes::new(&self.geometry);
                for (image, out) in inputs.zip(outputs) {
                    // SAFETY: the caller's contract: the CPU has `S`'s instructions.
                    unsafe { self.channels_first::<S>(image, out, &mut phases) };
                }
            }
            Layout::ChannelsLast => {
                for (image, out) in inputs.zip(outputs) {
                    // SAFETY: the caller's contract: the CPU has `S`'s instructions.
                    unsafe { points::sweep::<S, _>(self, image, out) };
                }
            }
        }
    }
}

impl Depthwise {
    /// `kernel` is `[C][kh][kw]` (ONNX's `[C, 1, kh, kw]`), `bias` one per channel.
    pub fn new(geometry: Geometry, kernel: &[f32], bias: &[f32], clip: Clip) -> Result<Self, WeightsError> {
        let (channels, taps) = (geometry.channels, geometry.taps());
        if kernel.len() != channels * taps {
            return Err(WeightsError::Kernel {
                found: kernel.len(),
                channels,
                taps,
            });
        }
        if bias.len() != channels {
            return Err(WeightsError::Bias {
                found: bias.len(),
                channels,
            });
        }
        let weights = match geometry.layout {
            Layout::ChannelsFirst => kernel.to_vec(),
            Layout::ChannelsLast => (0..taps)
                .flat_map(|tap| (0..channels).map(move |c| kernel[c * taps + tap]))
                .collect(),
        };
        Ok(Self {
            geometry,
            weights,
            bias: bias.to_vec(),
            clip,
            isa: Isa::best(),
        })
    }

    /// The same convolution over the other layout (`layout`, the weights reordered for its sweep), on the
    /// same ISA.
    pub fn in_layout(&self, layout: Layout) -> Result<Self, WeightsError> {
        let (channels, taps) = (self.geometry.channels, self.geometry.taps());
        // Back to `[C][kh * kw]`, the order `new` takes.
        let kernel: Vec<f32> = match self.geometry.layout {
            Layout::ChannelsFirst => self.weights.clone(),
            Layout::ChannelsLast => (0..channels)
                .flat_map(|c| (0..taps).map(move |tap| tap * channels + c))
                .map(|at| self.weights[at])
                .collect(),
        };
        let geometry = Geometry {
            layout,
            ..self.geometry.clone()
        };
        let made = Self::new(geometry, &kernel, &self.bias, self.clip)?;
        Ok(Self {
            isa: self.isa,
            ..made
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

    pub(crate) fn clip(&self) -> Clip {
        self.clip
    }

    /// Convolves each image of `input` (a whole number of [`Geometry::input_len`]) into `output`
    /// (as many [`Geometry::output_len`]). `None` when the lengths do not match.
    pub fn run(&self, input: &[f32], output: &mut [f32]) -> Option<()> {
        self.run_into(input, as_uninit(output))
    }

    /// [`Depthwise::run`] into memory not yet written: when it answers `Some`, every value of `output`
    /// has been written.
    pub(crate) fn run_into(&self, input: &[f32], output: &mut [MaybeUninit<f32>]) -> Option<()> {
        run_images(self, input, output)
    }

    /// # Safety
    /// The CPU has `S`'s instructions.
    #[inline(always)]
    unsafe fn channels_first<S: Simd>(
        &self,
        image: &[f32],
        out: &mut [MaybeUninit<f32>],
        phases: &mut PhasePlanes,
    ) {
        let g = &self.geometry;
        let [h, w] = g.input_hw;
        let [out_h, out_w] = g.output_hw;
        let taps = g.taps();
        let phase_w = phases.width;
        for (c, (plane, out_plane)) in image
            .chunks_exact(h * w)
            .zip(out.chunks_exact_mut(out_h * out_w))
            .enumerate()
        {
            let kernel = &self.weights[c * taps..(c + 1) * taps];
            // SAFETY: the caller's contract: the CPU has `S`'s instructions.
            unsafe { phases.fill::<S>(g, plane) };
            // SAFETY: the caller's contract: the CPU has `S`'s instructions.
            unsafe { phases.sweep::<S>(kernel, self.bias[c], self.clip) };
            for (row, out_row) in out_plane.chunks_exact_mut(out_w).enumerate() {
                // SAFETY: the caller's contract: the CPU has `S`'s instructions.
                unsafe { simd::copy::<S>(out_row, &phases.sums[row * phase_w..]) };
            }
        }
    }
}

/// Channels last: each output point a run of channels ([`points::sweep`]).
impl PointKernel for Depthwise {
    fn geometry(&self) -> &Geometry {
        &self.geometry
    }

    fn point_len(&self) -> usize {
        self.geometry.channels
    }

    /// Channels `c..c + N` of one output point, channels last: the bias plus the taps inside the input.
    #[inline(always)]
    fn point_block<S: Simd, const N: usize>(
        &self,
        image: &[f32],
        taps: &Taps,
        c: usize,
        out_point: &mut [MaybeUninit<f32>],
    ) {
        let g = &self.geometry;
        let channels = g.channels;
        let [_, w] = g.input_hw;
        let [_, kw] = g.kernel_hw;
        let [pt, pl] = g.pad_before_hw;
        let mut acc = [0.0f32; N];
        acc.copy_from_slice(&self.bias[c..c + N]);
        for a in taps.rows.clone() {
            let iy = taps.origin[0] + a - pt;
            for b in taps.cols.clone() {
                let ix = taps.origin[1] + b - pl;
                let at = (iy * w + ix) * channels + c;
                let tap = (a * kw + b) * channels + c;
                block::<S, N>(&mut acc, &self.weights[tap..tap + N], &image[at..at + N]);
            }
        }
        for (o, &s) in out_point[c..c + N].iter_mut().zip(&acc) {
            o.write(self.clip.apply(s));
        }
    }

    /// Channels `c..c + V * S::LANES` (`V` vectors) of the `P` output points from `(y, x)` along the row,
    /// channels last, whose windows lie inside the input's columns; `rows` are the kernel rows inside its
    /// rows. `points` starts at the first point's channels. Each tap's weights are loaded once for all
    /// `P` points.
    ///
    /// # Safety
    /// The CPU has `S`'s instructions.
    #[inline(always)]
    unsafe fn points_block<S: Simd, const P: usize, const V: usize>(
        &self,
        image: &[f32],
        [y, x]: [usize; 2],
        rows: std::ops::Range<usize>,
        c: usize,
        points: &mut [MaybeUninit<f32>],
    ) {
        let g = &self.geometry;
        let (channels, lanes) = (g.channels, S::LANES);
        let ([_, w], [_, kw], [sh, sw], [pt, pl]) = (g.input_hw, g.kernel_hw, g.stride_hw, g.pad_before_hw);
        // SAFETY: the caller's contract: the CPU has `S`'s instructions.
        let mut acc = [unsafe { points::load_vectors::<S, V>(&self.bias[c..]) }; P];
        for a in rows {
            let iy = y * sh + a - pt;
            for b in 0..kw {
                let tap = &self.weights[(a * kw + b) * channels + c..];
                // SAFETY: the caller's contract: the CPU has `S`'s instructions.
                let weights = unsafe { points::load_vectors::<S, V>(tap) };
                // The first point's input at this tap; the others follow `sw` points apart.
                let at = (iy * w + x * sw + b - pl) * channels + c;
                let values = &image[at..at + (P - 1) * sw * channels + V * lanes];
                for (p, sums) in acc.iter_mut().enumerate() {
                    let point = &values[p * sw * channels..];
                    for (v, (sum, &weight)) in sums.iter_mut().zip(&weights).enumerate() {
                        // SAFETY: the caller's contract: the CPU has `S`'s instructions.
                        *sum = unsafe { S::madd(weight, S::load(&point[v * lanes..]), *sum) };
                    }
                }
            }
        }
        let clip = [self.clip.lo, self.clip.hi];
        // SAFETY: the caller's contract: the CPU has `S`'s instructions.
        unsafe { points::store_points::<S, P, V>(&acc, clip, points, [channels, c]) };
    }
}

/// `N` lanes of `acc += k * x`, written with fixed-size arrays so the compiler keeps them in registers.
#[inline(always)]
fn block<S: Simd, const N: usize>(acc: &mut [f32; N], ks: &[f32], xs: &[f32]) {
    let (ks, xs) = (&ks[..N], &xs[..N]);
    for i in 0..N {
        acc[i] = S::madd_scalar(ks[i], xs[i], acc[i]);
    }
}

/// The scratch of the channels-first sweep: one channel's phase planes, the offsets of each tap into
/// them, and the flat run of sums.
struct PhasePlanes {
    /// Phase planes one after the other, then [`MAX_BLOCK`] zeros so the last block may read past the run.
    values: Vec<f32>,
    /// Per tap (row-major over the kernel): where its run starts in `values`.
    tap_offsets: Vec<usize>,
    /// Rows and columns of one phase plane.
    height: usize,
    width: usize,
    /// Phases along rows and columns (the stride, or the kernel size where it is smaller).
    phases_hw: [usize; 2],
    /// Outputs computed per channel: `(out_h - 1) * width + out_w`.
    run: usize,
    /// The run's outputs (bias added, clipped), then room for the last block's.
    sums: Vec<f32>,
}

impl PhasePlanes {
    fn new(g: &Geometry) -> Self {
        let [kh, kw] = g.kernel_hw;
        let [sh, sw] = g.stride_hw;
        let [out_h, out_w] = g.output_hw;
        let height = out_h + (kh - 1) / sh;
        let width = out_w + (kw - 1) / sw;
        let phases_hw = [sh.min(kh), sw.min(kw)];
        let plane = height * width;
        let tap_offsets = (0..kh)
            .flat_map(|a| {
                (0..kw).map(move |b| {
                    let phase = (a % sh) * phases_hw[1] + b % sw;
                    phase * plane + (a / sh) * width + b / sw
                })
            })
            .collect();
        let run = (out_h - 1) * width + out_w;
        Self {
            // Zeros once: the padding's places are never written, the input's are rewritten per channel.
            values: vec![0.0; phases_hw[0] * phases_hw[1] * plane + MAX_BLOCK],
            tap_offsets,
            height,
            width,
            phases_hw,
            run,
            sums: vec![0.0; run.div_ceil(MAX_BLOCK) * MAX_BLOCK],
        }
    }

    /// The run of one channel into [`PhasePlanes::sums`]: `sums[i] = clip(bias + sum over taps t of
    /// kernel[t] * values[tap_offsets[t] + i])`, in blocks of four vectors, then single vectors.
    ///
    /// # Safety
    /// The CPU has `S`'s instructions.
    #[inline(always)]
    unsafe fn sweep<S: Simd>(&mut self, kernel: &[f32], bias: f32, clip: Clip) {
        let lanes = S::LANES;
        let block = BLOCK_VECTORS * lanes;
        // SAFETY: the caller's contract: the CPU has `S`'s instructions.
        let (bias, lo, hi) = unsafe { (S::splat(bias), S::splat(clip.lo), S::splat(clip.hi)) };
        let (whole, vectors) = (self.run / block, self.run.div_ceil(lanes));
        for start in (0..whole).map(|b| b * block) {
            let mut acc = [bias; BLOCK_VECTORS];
            for (&weight, &offset) in kernel.iter().zip(&self.tap_offsets) {
                let src = &self.values[offset + start..offset + start + block];
                // SAFETY: the caller's contract: the CPU has `S`'s instructions.
                let weight = unsafe { S::splat(weight) };
                for (v, a) in acc.iter_mut().enumerate() {
                    // SAFETY: the caller's contract: the CPU has `S`'s instructions.
                    *a = unsafe { S::madd(weight, S::load(&src[v * lanes..]), *a) };
                }
            }
            let dst = as_uninit(&mut self.sums[start..start + block]);
            for (v, &a) in acc.iter().enumerate() {
                // SAFETY: the caller's contract: the CPU has `S`'s instructions.
                unsafe { S::store(&mut dst[v * lanes..], S::clip(a, lo, hi)) };
            }
        }
        for start in (whole * BLOCK_VECTORS..vectors).map(|v| v * lanes) {
            let mut acc = bias;
            for (&weight, &offset) in kernel.iter().zip(&self.tap_offsets) {
                let src = &self.values[offset + start..offset + start + lanes];
                // SAFETY: the caller's contract: the CPU has `S`'s instructions.
                acc = unsafe { S::madd(S::splat(weight), S::load(src), acc) };
            }
            let dst = as_uninit(&mut self.sums[start..start + lanes]);
            // SAFETY: the caller's contract: the CPU has `S`'s instructions.
            unsafe { S::store(dst, S::clip(acc, lo, hi)) };
        }
    }

    /// Copies one channel's `plane` into the phase planes (`phase[pr][pc][r][c] = padded[r*sh + pr][c*sw + pc]`).
    ///
    /// # Safety
    /// The CPU has `S`'s instructions.
    #[inline(always)]
    unsafe fn fill<S: Simd>(&mut self, g: &Geometry, plane: &[f32]) {
        let [h, w] = g.input_hw;
        let [sh, sw] = g.stride_hw;
        let [pt, pl] = g.pad_before_hw;
        let size = self.height * self.width;
        for pr in 0..self.phases_hw[0] {
            for pc in 0..self.phases_hw[1] {
                let phase = (pr * self.phases_hw[1] + pc) * size;
                // Columns c whose padded column c*sw + pc - pl lies in 0..w.
                let first = pl.saturating_sub(pc).div_ceil(sw);
                let last = (w + pl).saturating_sub(pc).div_ceil(sw).min(self.width);
                if first >= last {
                    continue;
                }
                for r in 0..self.height {
                    let padded_row = r * sh + pr;
                    if padded_row < pt || padded_row - pt >= h {
                        continue;
                    }
                    let row = (padded_row - pt) * w;
                    let src = &plane[row + first * sw + pc - pl..row + w];
                    let dst = &mut self.values[phase + r * self.width + first..phase + r * self.width + last];
                    // SAFETY: the caller's contract.
                    unsafe { gather::<S>(as_uninit(dst), src, sw) };
                }
            }
        }
    }
}

/// `dst[i] = src[i * step]` for every `i` of `dst` (`src` holds them all): vector copies at steps 1 and 2.
///
/// # Safety
/// The CPU has `S`'s instructions.
#[inline(always)]
unsafe fn gather<S: Simd>(dst: &mut [MaybeUninit<f32>], src: &[f32], step: usize) {
    match step {
        // SAFETY: the caller's contract: the CPU has `S`'s instructions.
        1 => unsafe { simd::copy::<S>(dst, src) },
        // SAFETY: the caller's contract: the CPU has `S`'s instructions.
        2 => unsafe { simd::copy_evens::<S>(dst, src) },
        _ => {
            for (d, &s) in dst.iter_mut().zip(src.iter().step_by(step)) {
                d.write(s);
            }
        }
    }
}
