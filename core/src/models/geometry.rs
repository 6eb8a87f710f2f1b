//! The shape of a 2-D convolution over an image with zero padding: sizes, strides, padding and the output
//! size they give ([`Geometry`]), where the channels lie ([`Layout`]), and which taps of an output point
//! fall inside the input ([`Taps`]). What our depthwise and image convolutions (and the sweep they share,
//! `points`) read of a convolution. Plain arithmetic.

/// Where the channel axis is, relative to the image's rows and columns.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Layout {
    /// `[C, H, W]` per image: each channel a plane.
    ChannelsFirst,
    /// `[H, W, C]` per image: each point a vector of channels.
    ChannelsLast,
}

/// The shape of one depthwise convolution (and of the image convolution, `channels` its input's): sizes,
/// strides and zero padding, per image of the batch.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct Geometry {
    pub layout: Layout,
    pub channels: usize,
    /// Input rows and columns.
    pub input_hw: [usize; 2],
    pub kernel_hw: [usize; 2],
    pub stride_hw: [usize; 2],
    /// Zero rows above and columns left of the input.
    pub pad_before_hw: [usize; 2],
    /// Output rows and columns.
    pub output_hw: [usize; 2],
}

/// Why sizes do not make a depthwise convolution.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum GeometryError {
    #[error("a depthwise convolution needs at least one channel, kernel tap, stride step and input point")]
    Empty,
    #[error("the {kernel}-tap kernel is larger than the padded input ({padded})")]
    KernelLargerThanInput { kernel: usize, padded: usize },
}

impl Geometry {
    /// The geometry of a convolution of `input_hw` with `kernel_hw` at `stride_hw`, padded with
    /// `pad_before_hw` and `pad_after_hw` zeros; the output size follows.
    pub fn new(
        layout: Layout,
        channels: usize,
        input_hw: [usize; 2],
        kernel_hw: [usize; 2],
        stride_hw: [usize; 2],
        pad_before_hw: [usize; 2],
        pad_after_hw: [usize; 2],
    ) -> Result<Self, GeometryError> {
        let sizes = [channels, input_hw[0], input_hw[1], kernel_hw[0], kernel_hw[1]];
        if sizes.contains(&0) || stride_hw.contains(&0) {
            return Err(GeometryError::Empty);
        }
        let mut output_hw = [0; 2];
        for axis in 0..2 {
            let padded = input_hw[axis] + pad_before_hw[axis] + pad_after_hw[axis];
            if kernel_hw[axis] > padded {
                return Err(GeometryError::KernelLargerThanInput {
                    kernel: kernel_hw[axis],
                    padded,
                });
            }
            output_hw[axis] = (padded - kernel_hw[axis]) / stride_hw[axis] + 1;
        }
        Ok(Self {
            layout,
            channels,
            input_hw,
            kernel_hw,
            stride_hw,
            pad_before_hw,
            output_hw,
        })
    }

    /// Values in one image of the input.
    pub fn input_len(&self) -> usize {
        self.channels * self.input_hw[0] * self.input_hw[1]
    }

    /// Values in one image of the output.
    pub fn output_len(&self) -> usize {
        self.channels * self.output_hw[0] * self.output_hw[1]
    }

    /// Taps of the kernel.
    pub(crate) fn taps(&self) -> usize {
        self.kernel_hw[0] * self.kernel_hw[1]
    }

    /// The output columns whose kernel window lies inside the input's columns (no padding read).
    pub(crate) fn interior_columns(&self) -> std::ops::Range<usize> {
        let ([_, w], [_, kw], [_, sw], [_, pl]) =
            (self.input_hw, self.kernel_hw, self.stride_hw, self.pad_before_hw);
        let first = pl.div_ceil(sw);
        // Columns x with x * sw + kw <= w + pl.
        let end = (w + pl).checked_sub(kw).map_or(0, |room| room / sw + 1);
        first..end.min(self.output_hw[1]).max(first)
    }
}

/// The taps of one output point that fall inside the input: kernel rows and columns, and the point's
/// place in the padded input.
pub(crate) struct Taps {
    pub rows: std::ops::Range<usize>,
    pub cols: std::ops::Range<usize>,
    pub origin: [usize; 2],
}

impl Taps {
    /// The taps of output point `(y, x)` of `g`.
    #[inline(always)]
    pub(crate) fn of(g: &Geometry, y: usize, x: usize) -> Self {
        let origin = [y * g.stride_hw[0], x * g.stride_hw[1]];
        Self {
            rows: inside(origin[0], g.pad_before_hw[0], g.input_hw[0], g.kernel_hw[0]),
            cols: inside(origin[1], g.pad_before_hw[1], g.input_hw[1], g.kernel_hw[1]),
            origin,
        }
    }
}

/// The kernel rows (or columns) `0..k` whose tap at `origin + t - pad` falls inside `0..len`.
#[inline(always)]
fn inside(origin: usize, pad: usize, len: usize, k: usize) -> std::ops::Range<usize> {
    let first = pad.saturating_sub(origin);
    let last = (len + pad).saturating_sub(origin).min(k);
    first..last.max(first)
}
