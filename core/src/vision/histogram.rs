//! The target's colour model: a masked 1-D hue histogram over a window, `cv2.calcHist([hsv_roi], [0],
//! mask_roi, [bins], [0, 180])`, and its MINMAX normalisation to 0..255 (`cv2.normalize`), both with
//! OpenCV's arithmetic so the back-projection table comes out the same.

use super::{HsvImage, Plane, Rect, VisionError};

/// Hue values are binned over `0..HUE_RANGE` (OpenCV's 8-bit hue, degrees / 2).
pub const HUE_RANGE: f64 = 180.0;

/// Bin of hue `hue` as `calcHist`'s uniform lookup table: `cvFloor(hue * bins / 180)` in double,
/// clamped to the last bin; `None` at or above the range's upper bound (never reached by 8-bit HSV).
pub(crate) fn hue_bin(hue: u8, bins: usize) -> Option<usize> {
    let scale = bins as f64 / HUE_RANGE;
    let hue = f64::from(hue);
    // `hue * scale - scale * low` with low = 0, as OpenCV computes it (a `-0.0` that changes nothing).
    (hue < HUE_RANGE).then(|| ((hue * scale).floor() as usize).min(bins - 1))
}

/// Pixel counts per hue bin.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct HueHistogram {
    counts: Vec<u32>,
}

impl HueHistogram {
    /// Hues of the pixels inside `window` (clipped to the image) whose `mask` is non-zero.
    pub(crate) fn of_window(
        hsv: &HsvImage,
        mask: &Plane,
        window: Rect,
        bins: usize,
    ) -> Result<Self, VisionError> {
        if !(1..=256).contains(&bins) {
            return Err(VisionError::Bins(bins));
        }
        VisionError::check_size((hsv.width(), hsv.height()), (mask.width(), mask.height()))?;
        let frame = Rect::frame(hsv.width(), hsv.height());
        let roi = window.intersect(frame);
        if roi.is_empty() {
            return Err(VisionError::WindowOutside {
                x: window.x,
                y: window.y,
                width: window.width,
                height: window.height,
                frame_width: hsv.width(),
                frame_height: hsv.height(),
            });
        }
        let bin_of: [Option<usize>; 256] = std::array::from_fn(|hue| hue_bin(hue as u8, bins));
        let mut counts = vec![0u32; bins];
        let (xs, _) = roi.ranges();
        for (y, mask_row) in mask.rows_in(roi) {
            let start = y * hsv.width();
            let hsv_row = hsv
                .pixels()
                .get(start + xs.start..start + xs.end)
                .unwrap_or_default();
            for (&m, p) in mask_row.iter().zip(hsv_row) {
                if let Some(count) = bin_of[usize::from(p.h)]
                    .filter(|_| m != 0)
                    .and_then(|b| counts.get_mut(b))
                {
                    *count += 1;
                }
            }
        }
        Ok(Self { counts })
    }

    pub fn counts(&self) -> &[u32] {
        &self.counts
    }

    /// `cv2.normalize(hist, hist, 0, 255, NORM_MINMAX)` on the float histogram, as OpenCV computes it:
    /// the scale `255 * (1 / (max - min))` in double rounded to float, the shift `-(min * scale)` to
    /// float, then one fused multiply-add per bin in float (the AVX2 `convertTo` path cv2 runs).
    /// All bins equal gives all zeros, like OpenCV.
    pub(crate) fn normalized(&self) -> Vec<f32> {
        let bins = self.counts.iter().map(|&c| c as f32);
        let min = f64::from(bins.clone().fold(f32::INFINITY, f32::min));
        let max = f64::from(bins.clone().fold(f32::NEG_INFINITY, f32::max));
        let inverse_range = if max - min > f64::EPSILON {
            1.0 / (max - min)
        } else {
            0.0
        };
        let scale = (255.0 * inverse_range) as f32;
        let shift = 0.0f32 - (min * f64::from(scale)) as f32;
        bins.map(|count| count.mul_add(scale, shift)).collect()
    }
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;

    #[test]
    fn bins_like_calc_hist() {
        // 16 bins over 0..180: 11.25 hues per bin; hue 45 is exactly the start of bin 4.
        let bins: Vec<usize> = [0u8, 11, 12, 44, 45, 90, 134, 135, 179]
            .iter()
            .map(|&h| hue_bin(h, 16).unwrap())
            .collect();
        assert_eq!(bins, [0, 0, 1, 3, 4, 8, 11, 12, 15]);
        assert_eq!(hue_bin(180, 16), None);
        assert_eq!(hue_bin(255, 1), None);
        assert_eq!(hue_bin(179, 256), Some(254));
    }

    #[test]
    fn normalisation_like_cv2() {
        // cv2.normalize(np.float32([[3], [0], [7], [1234]]), None, 0, 255, cv2.NORM_MINMAX), cv2 4.14.
        let hist = HueHistogram {
            counts: vec![3, 0, 7, 1234],
        };
        assert_eq!(hist.normalized(), [0.61993515, 0.0, 1.4465154, 255.0]);
        // Min above zero: the fused multiply-add leaves the minimum at 5.96e-8, not 0, as in cv2.
        let hist = HueHistogram {
            counts: vec![17, 5, 400, 9],
        };
        assert_eq!(hist.normalized(), [7.7468357, 5.9604645e-8, 255.0, 2.5822785]);
        let flat = HueHistogram { counts: vec![5, 5] };
        assert_eq!(flat.normalized(), [0.0, 0.0]);
    }
}
