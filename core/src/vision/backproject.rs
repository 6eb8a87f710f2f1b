//! Back-projection: each pixel's hue looked up in the normalised histogram, ANDed with the mask
//! (`cv2.calcBackProject([hsv], [0], hist, [0, 180], 1) & mask`). [`back_project`] is that, stage by
//! stage on an HSV image; [`back_project_frame`] fuses HSV, mask and lookup in one pass over the camera
//! frame (no HSV image, no mask image) and gives the same bytes.

use super::histogram::hue_bin;
use super::hsv::hsv_parts;
use super::{ColorFrame, HsvImage, HsvMask, Plane, Rect, VisionError};

/// Pixels per piece of a row in the fused pass (stack buffers, no allocation).
const PIECE_PX: usize = 256;
/// The fused pass's code for a pixel the mask drops: not a hue, and the table maps it to 0.
const MASKED: u8 = 255;

/// The histogram as a table from hue (0..=255) to probability 0..=255.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct HueLut {
    by_hue: [u8; 256],
}

impl HueLut {
    /// From the histogram's bin values (normally [`super::HueHistogram::normalized`]) as
    /// `calcBackProject` builds its table: `saturate_cast<uchar>(bin value)`, i.e. round half to even
    /// and clamp to 0..=255; hues outside `0..180` (and so [`MASKED`]) get 0.
    pub(crate) fn new(bin_values: &[f32]) -> Result<Self, VisionError> {
        if !(1..=256).contains(&bin_values.len()) {
            return Err(VisionError::Bins(bin_values.len()));
        }
        let by_hue = std::array::from_fn(|hue| {
            hue_bin(hue as u8, bin_values.len())
                .and_then(|bin| bin_values.get(bin))
                .map_or(0, |&value| value.round_ties_even().clamp(0.0, 255.0) as u8)
        });
        Ok(Self { by_hue })
    }

    pub(crate) fn get(&self, hue: u8) -> u8 {
        self.by_hue[usize::from(hue)]
    }
}

/// Stage by stage: `lut[h] & mask` for each pixel of `hsv`, into `out` (resized).
pub fn back_project(hsv: &HsvImage, lut: &HueLut, mask: &Plane, out: &mut Plane) -> Result<(), VisionError> {
    VisionError::check_size((hsv.width(), hsv.height()), (mask.width(), mask.height()))?;
    out.resize(hsv.width(), hsv.height());
    for ((o, p), &m) in out.data_mut().iter_mut().zip(hsv.pixels()).zip(mask.data()) {
        *o = lut.get(p.h) & m;
    }
    Ok(())
}

/// Fused: the masked back-projection of a camera frame in one pass, into `out` (resized). The same bytes
/// as [`super::to_hsv`], [`HsvMask::apply`] and [`back_project`] in turn. Each piece of a row is read as
/// planar RGB, turned into hue-or-[`MASKED`] codes by a branch-free loop the compiler vectorises, then
/// looked up. On x86_64 CPUs with AVX2 the same code is compiled a second time for AVX2 (8 lanes, not
/// SSE2's 4) and picked at run time; wasm32 builds vectorise with SIMD128.
pub fn back_project_frame(frame: &impl ColorFrame, lut: &HueLut, mask: HsvMask, out: &mut Plane) {
    back_project_region(frame, lut, mask, out, Rect::frame(frame.width(), frame.height()));
}

/// [`back_project_frame`] inside `region` only (cut to the frame). `out`'s pixels outside the region keep
/// what they held; an `out` of another size than the frame is first replaced by an all-zero one.
pub fn back_project_region(
    frame: &impl ColorFrame,
    lut: &HueLut,
    mask: HsvMask,
    out: &mut Plane,
    region: Rect,
) {
    if (out.width(), out.height()) != (frame.width(), frame.height()) {
        *out = Plane::new(frame.width(), frame.height());
    }
    let region = region.intersect(Rect::frame(frame.width(), frame.height()));
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the function only needs AVX2, which this CPU has (checked just above).
        unsafe { back_project_rows_avx2(frame, lut, mask, out, region) };
        return;
    }
    back_project_rows(frame, lut, mask, out, region);
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn back_project_rows_avx2(
    frame: &impl ColorFrame,
    lut: &HueLut,
    mask: HsvMask,
    out: &mut Plane,
    region: Rect,
) {
    back_project_rows(frame, lut, mask, out, region);
}

#[inline(always)]
fn back_project_rows(frame: &impl ColorFrame, lut: &HueLut, mask: HsvMask, out: &mut Plane, region: Rect) {
    let width = out.width().max(1);
    let (columns, rows) = region.ranges();
    let ([mut r, mut g, mut b], mut codes) = ([[0u8; PIECE_PX]; 3], [0u8; PIECE_PX]);
    for (y, row) in out
        .data_mut()
        .chunks_exact_mut(width)
        .enumerate()
        .skip(rows.start)
        .take(rows.len())
    {
        for (i, piece) in row[columns.clone()].chunks_mut(PIECE_PX).enumerate() {
            let n = piece.len();
            frame.planar_row(
                y,
                columns.start + i * PIECE_PX,
                &mut r[..n],
                &mut g[..n],
                &mut b[..n],
            );
            hue_codes(&r[..n], &g[..n], &b[..n], mask, &mut codes[..n]);
            for (o, &code) in piece.iter_mut().zip(&codes[..n]) {
                *o = lut.get(code);
            }
        }
    }
}

/// The hue of each pixel the mask keeps, [`MASKED`] for the others. The mask test is sign arithmetic,
/// not comparisons: wasm SIMD narrows comparison masks to bytes one lane at a time.
#[inline(always)]
fn hue_codes(r: &[u8], g: &[u8], b: &[u8], mask: HsvMask, codes: &mut [u8]) {
    let (s_min, v_min, v_max) = (
        i32::from(mask.s_min()),
        i32::from(mask.v_min()),
        i32::from(mask.v_max()),
    );
    for (((code, &r), &g), &b) in codes.iter_mut().zip(r).zip(g).zip(b) {
        let [h, s, v] = hsv_parts(i32::from(r), i32::from(g), i32::from(b));
        // -1 where a bound fails, 0 where all hold; h <= 179 so `h | 255` is MASKED.
        let dropped = ((s - s_min) | (v - v_min) | (v_max - v)) >> 31;
        *code = (h | (dropped & i32::from(MASKED))) as u8;
    }
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use proptest::prelude::*;

    use super::*;
    use crate::vision::{PackedFrame, PixelFormat, to_hsv};

    #[test]
    fn table_rounds_like_saturate_cast() {
        let lut = HueLut::new(&[26.579805, 2.5, 3.5, 255.00002, -4.0]).unwrap();
        // 5 bins of 36 hues each.
        assert_eq!([lut.get(0), lut.get(35), lut.get(36)], [27, 27, 2]);
        assert_eq!(
            [lut.get(72), lut.get(108), lut.get(144), lut.get(179)],
            [4, 255, 0, 0]
        );
        assert_eq!([lut.get(180), lut.get(255)], [0, 0]);
        assert_eq!(HueLut::new(&[]), Err(VisionError::Bins(0)));
    }

    proptest! {
        /// The fused pass equals the three OpenCV stages, on random frames, masks and histograms.
        #[test]
        fn fused_equals_staged(
            pixels in proptest::collection::vec(any::<u8>(), 7 * 5 * 3),
            hist in proptest::collection::vec(0.0f32..300.0, 1..20),
            s_min in any::<u8>(),
            v_min in 0u8..128,
        ) {
            let frame = PackedFrame::new(7, 5, PixelFormat::Bgr, &pixels).unwrap();
            let lut = HueLut::new(&hist).unwrap();
            let mask = HsvMask::new(s_min, v_min, 250).unwrap();
            let (mut hsv, mut mask_image, mut staged, mut fused) =
                (HsvImage::default(), Plane::default(), Plane::default(), Plane::default());
            to_hsv(&frame, &mut hsv);
            mask.apply(&hsv, &mut mask_image);
            back_project(&hsv, &lut, &mask_image, &mut staged).unwrap();
            back_project_frame(&frame, &lut, mask, &mut fused);
            prop_assert_eq!(staged, fused);
        }
    }
}
