//! RGB -> HSV in 8 bits exactly as OpenCV's `RGB2HSV_b` (`color_hsv.simd.hpp`, `COLOR_BGR2HSV`): H in
//! 0..=179 (degrees / 2), S and V in 0..=255, through the same 12-bit reciprocal tables and rounding.
//! Checked against cv2 4.14 on all 2^24 colours (`docs/camshift.md`).

use super::{ColorFrame, HsvImage};

const HSV_SHIFT: u32 = 12;
const ROUND: i32 = 1 << (HSV_SHIFT - 1);
const SATURATION_NUMERATOR: f32 = (255 << HSV_SHIFT) as f32;
const HUE_NUMERATOR: f32 = ((180 << HSV_SHIFT) / 6) as f32;

/// Adding this to a float in 0..2^23 leaves its value rounded to an integer in the mantissa bits.
const ROUNDING_MAGIC: f32 = 8_388_608.0;

/// OpenCV's `sdiv_table[divisor]` / `hdiv_table180[divisor]`, `round(numerator / divisor)` (entry 0 is 0,
/// which only ever multiplies 0). Computed instead of looked up so the loops over pixels vectorise (a
/// table lookup per pixel is a gather). The float quotient is within 0.04/divisor of the exact one, and
/// an exact quotient is never closer than 0.5/divisor to a rounding boundary, so rounding the float
/// gives OpenCV's table exactly (a test compares all entries). The rounding is the magic-number trick,
/// not `as i32`, whose saturation does not vectorise.
#[inline(always)]
fn reciprocal(numerator: f32, divisor: i32) -> i32 {
    (numerator / divisor.max(1) as f32 + ROUNDING_MAGIC).to_bits() as i32 - ROUNDING_MAGIC.to_bits() as i32
}

/// One HSV pixel, OpenCV's 8-bit convention.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Hsv {
    /// Hue in units of 2°, 0..=179.
    pub h: u8,
    pub s: u8,
    pub v: u8,
}

/// `[h, s, v]` of an 8-bit RGB pixel as OpenCV's `RGB2HSV_b` computes them, in `i32` lanes: branch-free,
/// so loops over pixels vectorise.
#[inline(always)]
pub(crate) fn hsv_parts(r: i32, g: i32, b: i32) -> [i32; 3] {
    let v = r.max(g).max(b);
    let diff = v - r.min(g).min(b);
    let s = (diff * reciprocal(SATURATION_NUMERATOR, v) + ROUND) >> HSV_SHIFT;
    // Which channel is the maximum picks the sextant; red wins ties, then green (as OpenCV).
    let sextant = if v == r {
        g - b
    } else if v == g {
        b - r + 2 * diff
    } else {
        r - g + 4 * diff
    };
    let h = (sextant * reciprocal(HUE_NUMERATOR, diff) + ROUND) >> HSV_SHIFT;
    [if h < 0 { h + 180 } else { h }, s, v]
}

/// OpenCV's HSV of an 8-bit RGB pixel.
#[inline(always)]
pub fn hsv_from_rgb(r: u8, g: u8, b: u8) -> Hsv {
    let [h, s, v] = hsv_parts(i32::from(r), i32::from(g), i32::from(b));
    // h is in 0..=179 and s, v in 0..=255 by construction (tested on every colour).
    Hsv {
        h: h as u8,
        s: s as u8,
        v: v as u8,
    }
}

/// The whole frame in HSV (`cv2.cvtColor(bgr, COLOR_BGR2HSV)`), into `out` (resized).
pub fn to_hsv(frame: &impl ColorFrame, out: &mut HsvImage) {
    out.resize(frame.width(), frame.height());
    let width = frame.width();
    for (y, row) in out.pixels_mut().chunks_exact_mut(width.max(1)).enumerate() {
        frame.map_row(y, 0, row, hsv_from_rgb);
    }
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use proptest::prelude::*;

    use super::*;

    #[test]
    fn reciprocals_equal_opencvs_tables() {
        // OpenCV: saturate_cast<int>((255 << 12) / (1. * i)) and ((180 << 12) / (6. * i)), rounded half even.
        for i in 1..256 {
            let s = (f64::from(255 << HSV_SHIFT) / f64::from(i)).round_ties_even() as i32;
            let h = (f64::from(180 << HSV_SHIFT) / (6.0 * f64::from(i))).round_ties_even() as i32;
            assert_eq!(reciprocal(SATURATION_NUMERATOR, i), s, "sdiv_table[{i}]");
            assert_eq!(reciprocal(HUE_NUMERATOR, i), h, "hdiv_table180[{i}]");
        }
    }

    #[test]
    fn matches_cv2_on_hand_checked_pixels() {
        // (r, g, b) -> cv2.cvtColor(COLOR_RGB2HSV), opencv-python-headless 4.14.0.94.
        let cases = [
            ((0, 0, 0), (0, 0, 0)),
            ((255, 0, 0), (0, 255, 255)),
            ((0, 255, 0), (60, 255, 255)),
            ((0, 0, 255), (120, 255, 255)),
            ((78, 97, 188), (115, 149, 188)),
            ((127, 150, 152), (92, 42, 152)),
            ((200, 30, 60), (175, 217, 200)),
            ((255, 255, 254), (30, 1, 255)),
            ((1, 0, 1), (150, 255, 1)),
        ];
        for ((r, g, b), (h, s, v)) in cases {
            assert_eq!(hsv_from_rgb(r, g, b), Hsv { h, s, v }, "rgb {r},{g},{b}");
        }
    }

    proptest! {
        /// Against the real-valued definition: H and S within one unit (OpenCV's 12-bit reciprocals
        /// round twice, e.g. S = 199 for 255·137/176 = 198.497), H circularly.
        #[test]
        fn close_to_real_valued_hsv(r in 0u8..=255, g in 0u8..=255, b in 0u8..=255) {
            let got = hsv_from_rgb(r, g, b);
            let (rf, gf, bf) = (f64::from(r), f64::from(g), f64::from(b));
            let v = rf.max(gf).max(bf);
            let diff = v - rf.min(gf).min(bf);
            prop_assert_eq!(got.v, r.max(g).max(b));
            let s = if v == 0.0 { 0.0 } else { 255.0 * diff / v };
            prop_assert!((f64::from(got.s) - s).abs() <= 1.0, "s {} vs {s}", got.s);
            if diff > 0.0 {
                let h_deg = if v == rf {
                    60.0 * (gf - bf) / diff
                } else if v == gf {
                    120.0 + 60.0 * (bf - rf) / diff
                } else {
                    240.0 + 60.0 * (rf - gf) / diff
                }
                .rem_euclid(360.0);
                let error = (f64::from(got.h) - h_deg / 2.0).rem_euclid(180.0);
                prop_assert!(error.min(180.0 - error) <= 1.0, "h {} vs {}", got.h, h_deg / 2.0);
            }
        }
    }
}
