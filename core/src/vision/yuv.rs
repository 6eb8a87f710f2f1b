//! YUV -> RGB exactly as OpenCV's `COLOR_YUV2BGR_I420` (`color_yuv.simd.hpp`): BT.601 limited range in
//! 20-bit fixed point, `max(0, Y - 16) * 1220542 + 2^19 + chroma term`, arithmetic shift right by 20,
//! saturated to 0..255. Same constants, same rounding, so the decoded pixels are OpenCV's byte for byte
//! (checked against cv2 4.14 on random frames, see `docs/camshift.md`).

const SHIFT: u32 = 20;
const HALF: i32 = 1 << (SHIFT - 1);
const CY: i32 = 1_220_542;
const CUB: i32 = 2_116_026;
const CUG: i32 = -409_993;
const CVG: i32 = -852_492;
const CVR: i32 = 1_673_527;

/// The chroma terms of one U, V sample (shared by a 2x2 block of pixels), rounding offset included.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Chroma {
    r: i32,
    g: i32,
    b: i32,
}

impl Chroma {
    #[inline(always)]
    pub(crate) fn new(u: u8, v: u8) -> Self {
        let (u, v) = (i32::from(u) - 128, i32::from(v) - 128);
        Self {
            r: HALF + CVR * v,
            g: HALF + CVG * v + CUG * u,
            b: HALF + CUB * u,
        }
    }

    #[inline(always)]
    pub(crate) fn rgb(self, y: u8) -> [u8; 3] {
        // Largest |sum| is 239 * CY + 128 * CUB < 2^31: no overflow.
        let y = (i32::from(y) - 16).max(0) * CY;
        let channel = |term: i32| ((y + term) >> SHIFT).clamp(0, 255) as u8;
        [channel(self.r), channel(self.g), channel(self.b)]
    }
}

/// One pixel: `[r, g, b]` of luma `y` with chroma `u` (Cb), `v` (Cr).
pub fn rgb_from_yuv(y: u8, u: u8, v: u8) -> [u8; 3] {
    Chroma::new(u, v).rgb(y)
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use proptest::prelude::*;

    use super::*;

    #[test]
    fn matches_cv2_on_hand_checked_pixels() {
        // cv2.cvtColor(I420, COLOR_YUV2RGB_I420), opencv-python-headless 4.14.0.94.
        assert_eq!(rgb_from_yuv(16, 128, 128), [0, 0, 0]);
        assert_eq!(rgb_from_yuv(235, 128, 128), [255, 255, 255]);
        assert_eq!(rgb_from_yuv(0, 0, 0), [0, 154, 0]);
        assert_eq!(rgb_from_yuv(255, 255, 255), [255, 125, 255]);
        assert_eq!(rgb_from_yuv(81, 90, 240), [254, 0, 0]);
        assert_eq!(rgb_from_yuv(145, 54, 34), [0, 255, 1]);
        assert_eq!(rgb_from_yuv(100, 150, 200), [213, 31, 142]);
    }

    proptest! {
        /// Against the real-valued BT.601 limited-range formula: the fixed point is within one step.
        #[test]
        fn close_to_bt601(y in 0u8..=255, u in 0u8..=255, v in 0u8..=255) {
            let luma = 255.0 / 219.0 * (f64::from(y) - 16.0).max(0.0);
            let (cb, cr) = (f64::from(u) - 128.0, f64::from(v) - 128.0);
            let exact = [
                luma + 1.596_027 * cr,
                luma - 0.391_762 * cb - 0.812_968 * cr,
                luma + 2.017_232 * cb,
            ];
            for (got, want) in rgb_from_yuv(y, u, v).iter().zip(exact) {
                prop_assert!((f64::from(*got) - want.clamp(0.0, 255.0)).abs() <= 1.0, "{got} vs {want}");
            }
        }
    }
}
