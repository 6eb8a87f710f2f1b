//! Camera frames as they arrive, borrowed and size-checked on construction: packed 8-bit RGB, BGR or
//! RGBA (a canvas' `ImageData` is RGBA) and planar I420 (Y4M files, webcams). [`ColorFrame`] reads any
//! of them as RGB pixels, so every later stage works on all four without a conversion pass.

use super::VisionError;
use super::yuv::Chroma;

/// Largest frame side accepted. Keeps every moment sum inside `u64` (see `moments.rs`).
pub const MAX_SIDE_PX: usize = 8192;

/// Byte order of a packed pixel.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PixelFormat {
    Rgb,
    Bgr,
    /// Canvas `ImageData`; alpha is ignored when reading and 255 when writing.
    Rgba,
}

impl PixelFormat {
    pub(crate) const fn channels(self) -> usize {
        match self {
            PixelFormat::Rgb | PixelFormat::Bgr => 3,
            PixelFormat::Rgba => 4,
        }
    }
}

/// Pixels per piece when a row is read through a stack buffer.
const PIECE_PX: usize = 128;

/// A frame read row by row as RGB pixels.
pub trait ColorFrame {
    fn width(&self) -> usize;
    fn height(&self) -> usize;

    /// Channels of pixels `(x0 + i, y)` into `r[i]`, `g[i]`, `b[i]` for `i < r.len()` (the three have one
    /// length). A row or span outside the frame leaves them as they are. The fast path: planar rows let
    /// the per-pixel maths after it vectorise.
    fn planar_row(&self, y: usize, x0: usize, r: &mut [u8], g: &mut [u8], b: &mut [u8]);

    /// `out[i] = f(r, g, b)` of pixel `(x0 + i, y)`; outside the frame `out` stays as it is.
    fn map_row<T>(&self, y: usize, x0: usize, out: &mut [T], mut f: impl FnMut(u8, u8, u8) -> T) {
        if y >= self.height() || x0 + out.len() > self.width() {
            return;
        }
        let ([mut r, mut g, mut b], mut x) = ([[0u8; PIECE_PX]; 3], x0);
        for piece in out.chunks_mut(PIECE_PX) {
            let n = piece.len();
            self.planar_row(y, x, &mut r[..n], &mut g[..n], &mut b[..n]);
            for (((o, &r), &g), &b) in piece.iter_mut().zip(&r).zip(&g).zip(&b) {
                *o = f(r, g, b);
            }
            x += n;
        }
    }

    /// Pixels `(x0 + i, y)` as `[r, g, b]` into `out[i]`; outside the frame `out` stays as it is. Packed
    /// frames copy their bytes straight across (no planar round trip).
    fn rgb_row(&self, y: usize, x0: usize, out: &mut [[u8; 3]]) {
        self.map_row(y, x0, out, |r, g, b| [r, g, b]);
    }

    /// The whole frame as packed pixels of `format` in `out` (resized; I420 in gives OpenCV's
    /// `COLOR_YUV2BGR_I420` / `RGB_I420` / `RGBA_I420` bytes).
    fn to_packed(&self, format: PixelFormat, out: &mut Vec<u8>)
    where
        Self: Sized,
    {
        match format {
            PixelFormat::Rgb => fill_packed::<3>(self, out, |r, g, b| [r, g, b]),
            PixelFormat::Bgr => fill_packed::<3>(self, out, |r, g, b| [b, g, r]),
            PixelFormat::Rgba => fill_packed::<4>(self, out, |r, g, b| [r, g, b, 255]),
        }
    }
}

fn fill_packed<const C: usize>(
    frame: &impl ColorFrame,
    out: &mut Vec<u8>,
    pixel: impl Fn(u8, u8, u8) -> [u8; C] + Copy,
) {
    let width = frame.width();
    out.resize(width * frame.height() * C, 0);
    let (pixels, _) = out.as_chunks_mut::<C>();
    for (y, row) in pixels.chunks_exact_mut(width.max(1)).enumerate() {
        frame.map_row(y, 0, row, pixel);
    }
}

pub(crate) fn check_size(width: usize, height: usize) -> Result<(), VisionError> {
    if (1..=MAX_SIDE_PX).contains(&width) && (1..=MAX_SIDE_PX).contains(&height) {
        Ok(())
    } else {
        Err(VisionError::FrameSize {
            width,
            height,
            max: MAX_SIDE_PX,
        })
    }
}

/// [`check_size`] plus 4:2:0's even sides (one chroma sample per 2x2 block).
pub(crate) fn check_i420_size(width: usize, height: usize) -> Result<(), VisionError> {
    check_size(width, height)?;
    if width % 2 == 1 || height % 2 == 1 {
        return Err(VisionError::OddI420Size { width, height });
    }
    Ok(())
}

fn check_length(
    what: &'static str,
    width: usize,
    height: usize,
    expected: usize,
    got: usize,
) -> Result<(), VisionError> {
    if expected == got {
        Ok(())
    } else {
        Err(VisionError::BufferLength {
            what,
            width,
            height,
            expected,
            got,
        })
    }
}

/// Packed pixels, rows without padding.
#[derive(Debug, Clone, Copy)]
pub struct PackedFrame<'a> {
    width: usize,
    height: usize,
    format: PixelFormat,
    pixels: &'a [u8],
}

impl<'a> PackedFrame<'a> {
    pub fn new(
        width: usize,
        height: usize,
        format: PixelFormat,
        pixels: &'a [u8],
    ) -> Result<Self, VisionError> {
        check_size(width, height)?;
        check_length(
            "pixel buffer",
            width,
            height,
            width * height * format.channels(),
            pixels.len(),
        )?;
        Ok(Self {
            width,
            height,
            format,
            pixels,
        })
    }

    pub fn format(&self) -> PixelFormat {
        self.format
    }

    pub fn pixels(&self) -> &'a [u8] {
        self.pixels
    }

    /// The bytes of pixels `(x0..x0 + n, y)`, `None` when the span leaves the frame.
    #[inline(always)]
    fn span(&self, y: usize, x0: usize, n: usize) -> Option<&'a [u8]> {
        let channels = self.format.channels();
        let start = (y * self.width + x0) * channels;
        let in_frame = y < self.height && x0 + n <= self.width;
        self.pixels.get(start..start + n * channels).filter(|_| in_frame)
    }
}

impl ColorFrame for PackedFrame<'_> {
    fn width(&self) -> usize {
        self.width
    }

    fn height(&self) -> usize {
        self.height
    }

    #[inline(always)]
    fn planar_row(&self, y: usize, x0: usize, r: &mut [u8], g: &mut [u8], b: &mut [u8]) {
        let Some(row) = self
            .span(y, x0, r.len())
            .filter(|_| g.len() == r.len() && b.len() == r.len())
        else {
            return;
        };
        match self.format {
            PixelFormat::Rgb => deinterleave::<3, 0, 2>(row, r, g, b),
            PixelFormat::Bgr => deinterleave::<3, 2, 0>(row, r, g, b),
            PixelFormat::Rgba => deinterleave::<4, 0, 2>(row, r, g, b),
        }
    }

    fn rgb_row(&self, y: usize, x0: usize, out: &mut [[u8; 3]]) {
        let Some(row) = self.span(y, x0, out.len()) else {
            return;
        };
        match self.format {
            PixelFormat::Rgb => out.as_flattened_mut().copy_from_slice(row),
            PixelFormat::Bgr => repack::<3, 2, 0>(row, out),
            PixelFormat::Rgba => repack::<4, 0, 2>(row, out),
        }
    }
}

/// A packed or an I420 frame, known only at run time (the page's frames come as either, from a canvas or
/// a video frame); it reads as the frame it holds.
#[derive(Debug, Clone, Copy)]
pub enum AnyFrame<'a> {
    Packed(PackedFrame<'a>),
    I420(I420Frame<'a>),
}

impl ColorFrame for AnyFrame<'_> {
    fn width(&self) -> usize {
        match self {
            AnyFrame::Packed(frame) => frame.width(),
            AnyFrame::I420(frame) => frame.width(),
        }
    }

    fn height(&self) -> usize {
        match self {
            AnyFrame::Packed(frame) => frame.height(),
            AnyFrame::I420(frame) => frame.height(),
        }
    }

    #[inline(always)]
    fn planar_row(&self, y: usize, x0: usize, r: &mut [u8], g: &mut [u8], b: &mut [u8]) {
        match self {
            AnyFrame::Packed(frame) => frame.planar_row(y, x0, r, g, b),
            AnyFrame::I420(frame) => frame.planar_row(y, x0, r, g, b),
        }
    }

    #[inline(always)]
    fn map_row<T>(&self, y: usize, x0: usize, out: &mut [T], f: impl FnMut(u8, u8, u8) -> T) {
        match self {
            AnyFrame::Packed(frame) => frame.map_row(y, x0, out, f),
            AnyFrame::I420(frame) => frame.map_row(y, x0, out, f),
        }
    }

    fn rgb_row(&self, y: usize, x0: usize, out: &mut [[u8; 3]]) {
        match self {
            AnyFrame::Packed(frame) => frame.rgb_row(y, x0, out),
            AnyFrame::I420(frame) => frame.rgb_row(y, x0, out),
        }
    }
}

/// Packed pixels of `C` channels (red at `R`, blue at `B`) to `[r, g, b]`.
#[inline(always)]
fn repack<const C: usize, const R: usize, const B: usize>(row: &[u8], out: &mut [[u8; 3]]) {
    let (pixels, _) = row.as_chunks::<C>();
    for (px, o) in pixels.iter().zip(out) {
        *o = [px[R], px[1], px[B]];
    }
}

/// One loop per layout, so the channel offsets are constants in the hot loop.
#[inline(always)]
fn deinterleave<const C: usize, const R: usize, const B: usize>(
    row: &[u8],
    r: &mut [u8],
    g: &mut [u8],
    b: &mut [u8],
) {
    let (pixels, _) = row.as_chunks::<C>();
    for (((px, r), g), b) in pixels.iter().zip(r).zip(g).zip(b) {
        (*r, *g, *b) = (px[R], px[1], px[B]);
    }
}

/// Planar 4:2:0: a full-size Y plane, then U (Cb) and V (Cr) at half width and half height.
#[derive(Debug, Clone, Copy)]
pub struct I420Frame<'a> {
    width: usize,
    height: usize,
    y: &'a [u8],
    u: &'a [u8],
    v: &'a [u8],
}

impl<'a> I420Frame<'a> {
    pub(crate) fn new(
        width: usize,
        height: usize,
        y: &'a [u8],
        u: &'a [u8],
        v: &'a [u8],
    ) -> Result<Self, VisionError> {
        check_i420_size(width, height)?;
        let chroma = width / 2 * (height / 2);
        check_length("Y plane", width, height, width * height, y.len())?;
        check_length("U plane", width, height, chroma, u.len())?;
        check_length("V plane", width, height, chroma, v.len())?;
        Ok(Self {
            width,
            height,
            y,
            u,
            v,
        })
    }

    /// Y, U and V back to back (a Y4M frame, OpenCV's `(height * 3 / 2) x width` I420 buffer).
    pub fn from_bytes(width: usize, height: usize, bytes: &'a [u8]) -> Result<Self, VisionError> {
        check_size(width, height)?;
        let luma = width * height;
        let expected = luma + 2 * (width / 2 * (height / 2));
        check_length("I420 buffer", width, height, expected, bytes.len())?;
        let (y, chroma) = bytes.split_at(luma);
        let (u, v) = chroma.split_at(chroma.len() / 2);
        Self::new(width, height, y, u, v)
    }

    pub fn planes(&self) -> [&'a [u8]; 3] {
        [self.y, self.u, self.v]
    }
}

impl ColorFrame for I420Frame<'_> {
    fn width(&self) -> usize {
        self.width
    }

    fn height(&self) -> usize {
        self.height
    }

    #[inline(always)]
    fn planar_row(&self, y: usize, x0: usize, r: &mut [u8], g: &mut [u8], b: &mut [u8]) {
        let (n, width, chroma_width) = (r.len(), self.width, self.width / 2);
        let chroma_row = y / 2 * chroma_width;
        let in_frame = y < self.height && x0 + n <= width && g.len() == n && b.len() == n;
        let (Some(luma), Some(u), Some(v)) = (
            self.y
                .get(y * width + x0..y * width + x0 + n)
                .filter(|_| in_frame),
            self.u.get(chroma_row + x0 / 2..chroma_row + chroma_width),
            self.v.get(chroma_row + x0 / 2..chroma_row + chroma_width),
        ) else {
            return;
        };
        // An odd start shares its chroma sample with the pixel before it: do it alone, pair up after.
        let lead = (x0 % 2).min(n);
        if lead == 1
            && let (Some(&l), Some(&cu), Some(&cv)) = (luma.first(), u.first(), v.first())
        {
            [r[0], g[0], b[0]] = Chroma::new(cu, cv).rgb(l);
        }
        let (r, g, b, luma) = (&mut r[lead..], &mut g[lead..], &mut b[lead..], &luma[lead..]);
        let (u, v) = (
            u.get(lead..).unwrap_or_default(),
            v.get(lead..).unwrap_or_default(),
        );
        let (r_pairs, r_tail) = r.as_chunks_mut::<2>();
        let (g_pairs, g_tail) = g.as_chunks_mut::<2>();
        let (b_pairs, b_tail) = b.as_chunks_mut::<2>();
        let (l_pairs, l_tail) = luma.as_chunks::<2>();
        // Plain slice iterators zipped: the loop vectorises.
        let pixels = r_pairs
            .iter_mut()
            .zip(g_pairs)
            .zip(b_pairs)
            .zip(l_pairs)
            .zip(u)
            .zip(v);
        for (((((r, g), b), l), &u), &v) in pixels {
            let c = Chroma::new(u, v);
            [r[0], g[0], b[0]] = c.rgb(l[0]);
            [r[1], g[1], b[1]] = c.rgb(l[1]);
        }
        let pairs = l_pairs.len();
        if let (Some(r), Some(g), Some(b), Some(&l), Some(&u), Some(&v)) = (
            r_tail.first_mut(),
            g_tail.first_mut(),
            b_tail.first_mut(),
            l_tail.first(),
            u.get(pairs),
            v.get(pairs),
        ) {
            [*r, *g, *b] = Chroma::new(u, v).rgb(l);
        }
    }
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use proptest::prelude::*;

    use super::*;
    use crate::vision::rgb_from_yuv;

    /// Pixel `(x, y)` of an I420 buffer, decoded one pixel at a time: the reference for the row reader.
    fn reference_rgb(width: usize, height: usize, bytes: &[u8], x: usize, y: usize) -> [u8; 3] {
        let chroma = (y / 2) * (width / 2) + x / 2;
        let u = bytes[width * height + chroma];
        let v = bytes[width * height + width * height / 4 + chroma];
        rgb_from_yuv(bytes[y * width + x], u, v)
    }

    proptest! {
        /// Any span of any row, odd starts and odd lengths included, decodes as pixel by pixel.
        #[test]
        fn i420_rows_equal_pixel_by_pixel_decoding(
            size in (1usize..12, 1usize..6),
            seed in any::<u64>(),
            span in (0usize..24, 0usize..24, 0usize..12),
        ) {
            let (width, height) = (2 * size.0, 2 * size.1);
            let mut rng = crate::rng::Rng::new(seed);
            let bytes: Vec<u8> = (0..width * height * 3 / 2).map(|_| rng.next_u64() as u8).collect();
            let frame = I420Frame::from_bytes(width, height, &bytes).unwrap();
            let (x0, len, y) = (span.0 % width, span.1 % (width - span.0 % width + 1), span.2 % height);
            let mut rgb = vec![[0u8; 3]; len];
            frame.map_row(y, x0, &mut rgb, |r, g, b| [r, g, b]);
            let want: Vec<[u8; 3]> = (x0..x0 + len).map(|x| reference_rgb(width, height, &bytes, x, y)).collect();
            prop_assert_eq!(rgb, want);
        }

        /// Packed frames read back their own channels, and I420 -> packed -> read gives the same RGB.
        #[test]
        fn packed_formats_agree(seed in any::<u64>()) {
            let (width, height) = (6, 4);
            let mut rng = crate::rng::Rng::new(seed);
            let bytes: Vec<u8> = (0..width * height * 3 / 2).map(|_| rng.next_u64() as u8).collect();
            let i420 = I420Frame::from_bytes(width, height, &bytes).unwrap();
            let mut want = vec![[0u8; 3]; width];
            for format in [PixelFormat::Rgb, PixelFormat::Bgr, PixelFormat::Rgba] {
                let mut packed = Vec::new();
                i420.to_packed(format, &mut packed);
                let frame = PackedFrame::new(width, height, format, &packed).unwrap();
                for y in 0..height {
                    let mut got = vec![[0u8; 3]; width];
                    frame.map_row(y, 0, &mut got, |r, g, b| [r, g, b]);
                    i420.map_row(y, 0, &mut want, |r, g, b| [r, g, b]);
                    prop_assert_eq!(&got, &want);
                    // The packed fast path reads the same pixels as the planar one, any span.
                    let x0 = rng.next_u64() as usize % width;
                    let mut span = vec![[0u8; 3]; width - x0];
                    frame.rgb_row(y, x0, &mut span);
                    prop_assert_eq!(&span[..], &want[x0..]);
                }
            }
        }
    }

    #[test]
    fn layouts_and_sizes() {
        let rgba = [1, 2, 3, 255, 4, 5, 6, 255];
        let frame = PackedFrame::new(2, 1, PixelFormat::Rgba, &rgba).unwrap();
        let mut bgr = Vec::new();
        frame.to_packed(PixelFormat::Bgr, &mut bgr);
        assert_eq!(bgr, [3, 2, 1, 6, 5, 4]);
        // Outside the frame: left as it was.
        let mut out = [[9u8; 3]; 2];
        frame.map_row(1, 0, &mut out, |r, g, b| [r, g, b]);
        assert_eq!(out, [[9; 3]; 2]);
        frame.rgb_row(1, 0, &mut out);
        frame.rgb_row(0, 1, &mut out);
        assert_eq!(out, [[9; 3]; 2]);
        let error = PackedFrame::new(2, 1, PixelFormat::Rgb, &rgba).unwrap_err();
        assert_eq!(
            error.to_string(),
            "pixel buffer holds 8 bytes, a 2x1 frame needs 6"
        );
        assert!(matches!(
            I420Frame::from_bytes(3, 2, &[0; 9]),
            Err(VisionError::BufferLength { .. })
        ));
        assert_eq!(
            I420Frame::new(3, 2, &[0; 6], &[0], &[0]).unwrap_err(),
            VisionError::OddI420Size { width: 3, height: 2 }
        );
        assert!(matches!(
            PackedFrame::new(0, 1, PixelFormat::Rgb, &[]),
            Err(VisionError::FrameSize { .. })
        ));
    }
}
