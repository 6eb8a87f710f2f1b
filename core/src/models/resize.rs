//! Bilinear resize of a frame to a model's input size, exactly as Pillow's `Image.resize(size,
//! Image.BILINEAR)`: a triangle filter whose support widens with the downscale factor (so shrinking a
//! 640x480 frame to 224x224 averages every source pixel instead of sampling 4 of them), 22-bit
//! fixed-point weights, a horizontal pass then a vertical pass, each rounded to 8 bits. The references
//! (onnxruntime on PIL-resized images) were made this way, so our model inputs match theirs pixel for
//! pixel. Coefficients and buffers are kept between frames of one size.

use crate::vision::ColorFrame;

/// Pillow's `PRECISION_BITS` for 8-bit images.
const PRECISION_BITS: u32 = 32 - 8 - 2;

/// Per output pixel along one axis: first source index, how many, and their weights.
#[derive(Debug, Clone, Default, PartialEq)]
struct Axis {
    in_size: usize,
    out_size: usize,
    taps: usize,
    spans: Vec<(usize, usize)>,
    weights: Vec<i32>,
}

impl Axis {
    /// Pillow's `precompute_coeffs` + `normalize_coeffs_8bpc` for the bilinear filter (support 1).
    fn new(in_size: usize, out_size: usize) -> Self {
        let scale = in_size as f64 / out_size as f64;
        let filter_scale = scale.max(1.0);
        let support = filter_scale;
        let taps = support.ceil() as usize * 2 + 1;
        let mut spans = Vec::with_capacity(out_size);
        let mut weights = vec![0i32; out_size * taps];
        let mut float = vec![0f64; taps];
        for (out, row) in weights.chunks_exact_mut(taps).enumerate() {
            let center = (out as f64 + 0.5) * scale;
            // Pillow truncates `center ± support + 0.5` towards zero, then clamps.
            let first = ((center - support + 0.5) as i64).max(0) as usize;
            let end = ((center + support + 0.5) as i64).clamp(0, in_size as i64) as usize;
            let count = end.saturating_sub(first).min(taps);
            let mut total = 0.0;
            for (i, w) in float.iter_mut().enumerate().take(count) {
                let x = ((i + first) as f64 - center + 0.5) / filter_scale;
                *w = (1.0 - x.abs()).max(0.0);
                total += *w;
            }
            for (fixed, w) in row.iter_mut().zip(&float).take(count) {
                let w = if total != 0.0 { w / total } else { *w };
                let scaled = w * f64::from(1u32 << PRECISION_BITS);
                *fixed = if scaled < 0.0 {
                    (scaled - 0.5) as i32
                } else {
                    (scaled + 0.5) as i32
                };
            }
            spans.push((first, count));
        }
        Self {
            in_size,
            out_size,
            taps,
            spans,
            weights,
        }
    }

    /// Source rows (or columns) any output uses: `first..end`.
    fn used(&self) -> (usize, usize) {
        let first = self.spans.first().map_or(0, |s| s.0);
        let end = self.spans.last().map_or(0, |s| s.0 + s.1);
        (first, end)
    }

    fn taps_of(&self, out: usize) -> (usize, &[i32]) {
        let (first, count) = self.spans[out];
        (first, &self.weights[out * self.taps..out * self.taps + count])
    }
}

#[inline(always)]
fn clip8(sum: i32) -> u8 {
    (sum >> PRECISION_BITS).clamp(0, 255) as u8
}

/// Resizes frames to one output size, reusing its coefficients and buffers.
#[derive(Debug, Clone, Default)]
pub struct Resizer {
    columns: Axis,
    rows: Axis,
    /// Horizontally resized rows, packed RGB.
    between: Vec<u8>,
    planes: [Vec<u8>; 3],
    /// One output row's fixed-point sums in the vertical pass.
    sums: Vec<i32>,
}

impl Resizer {
    pub fn new() -> Self {
        Self::default()
    }

    /// `frame` resized to `width`x`height`, packed RGB, into `out`.
    pub(crate) fn resize(&mut self, frame: &impl ColorFrame, width: usize, height: usize, out: &mut Vec<u8>) {
        let (in_w, in_h) = (frame.width(), frame.height());
        if (self.columns.in_size, self.columns.out_size) != (in_w, width) {
            self.columns = Axis::new(in_w, width);
        }
        if (self.rows.in_size, self.rows.out_size) != (in_h, height) {
            self.rows = Axis::new(in_h, height);
        }
        let (first_row, end_row) = self.rows.used();
        self.between.resize((end_row - first_row) * width * 3, 0);
        for plane in &mut self.planes {
            plane.resize(in_w, 0);
        }
        let half = 1i32 << (PRECISION_BITS - 1);
        for (y, row_out) in (first_row..end_row).zip(self.between.chunks_exact_mut(width * 3)) {
            let [r, g, b] = &mut self.planes;
            frame.planar_row(y, 0, r, g, b);
            for (x, px) in row_out.chunks_exact_mut(3).enumerate() {
                let (first, weights) = self.columns.taps_of(x);
                let span = first..first + weights.len();
                let mut sums = [half; 3];
                for (((&w, &r), &g), &b) in weights
                    .iter()
                    .zip(&r[span.clone()])
                    .zip(&g[span.clone()])
                    .zip(&b[span])
                {
                    sums[0] += i32::from(r) * w;
                    sums[1] += i32::from(g) * w;
                    sums[2] += i32::from(b) * w;
                }
                px.copy_from_slice(&sums.map(clip8));
            }
        }
        out.resize(width * height * 3, 0);
        let stride = width * 3;
        // Vertical pass a whole row at a time (one tap's source row after the other), so it vectorises.
        self.sums.resize(stride, 0);
        for (y, row_out) in out.chunks_exact_mut(stride).enumerate() {
            let (first, weights) = self.rows.taps_of(y);
            let first = first - first_row;
            self.sums.fill(half);
            for (i, &w) in weights.iter().enumerate() {
                let source = &self.between[(first + i) * stride..(first + i + 1) * stride];
                for (sum, &value) in self.sums.iter_mut().zip(source) {
                    *sum += i32::from(value) * w;
                }
            }
            for (value, &sum) in row_out.iter_mut().zip(&self.sums) {
                *value = clip8(sum);
            }
        }
    }
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;
    use crate::vision::{PackedFrame, PixelFormat};

    #[test]
    fn same_size_is_the_identity() {
        let pixels: Vec<u8> = (0..5 * 4 * 3).map(|i| (i * 7 % 256) as u8).collect();
        let frame = PackedFrame::new(5, 4, PixelFormat::Rgb, &pixels).unwrap();
        let mut out = Vec::new();
        Resizer::new().resize(&frame, 5, 4, &mut out);
        assert_eq!(out, pixels);
    }

    #[test]
    fn halving_widens_the_filter_like_pillow() {
        // Scale 2: support 2 px, so output 0 (centre 1.0) weighs sources 0, 1, 2 by 0.75, 0.75, 0.25
        // (normalised /1.75): 71; output 1 weighs 1, 2, 3 by 0.25, 0.75, 0.75: 209. A plain 2-tap
        // bilinear sample would give 50 and 228.
        let pixels: Vec<u8> = [0u8, 100, 200, 255].iter().flat_map(|&v| [v, v, v]).collect();
        let frame = PackedFrame::new(4, 1, PixelFormat::Rgb, &pixels).unwrap();
        let mut out = Vec::new();
        Resizer::new().resize(&frame, 2, 1, &mut out);
        assert_eq!(out, [71, 71, 71, 209, 209, 209]);
    }
}
