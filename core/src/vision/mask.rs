//! Which pixels count: OpenCV's `inRange(hsv, (0, s_min, v_min), (180, 255, v_max))`, the camshift
//! recipe's mask that drops washed-out (low S) and too dark or too bright (V) pixels whose hue is noise.

use super::{Hsv, HsvImage, Plane, VisionError};

/// Bounds on saturation and value; every hue passes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct HsvMask {
    s_min: u8,
    v_min: u8,
    v_max: u8,
}

impl Default for HsvMask {
    /// The camshift recipe's `(0, 60, 32)..(180, 255, 255)`.
    fn default() -> Self {
        Self {
            s_min: 60,
            v_min: 32,
            v_max: 255,
        }
    }
}

impl HsvMask {
    pub fn new(s_min: u8, v_min: u8, v_max: u8) -> Result<Self, VisionError> {
        if v_min > v_max {
            return Err(VisionError::MaskRange { v_min, v_max });
        }
        Ok(Self { s_min, v_min, v_max })
    }

    pub(crate) fn s_min(&self) -> u8 {
        self.s_min
    }

    pub(crate) fn v_min(&self) -> u8 {
        self.v_min
    }

    pub(crate) fn v_max(&self) -> u8 {
        self.v_max
    }

    /// Both bounds are inclusive, as `inRange`.
    #[inline(always)]
    pub(crate) fn contains(&self, hsv: Hsv) -> bool {
        hsv.s >= self.s_min && hsv.v >= self.v_min && hsv.v <= self.v_max
    }

    /// The mask image: 255 where [`HsvMask::contains`], else 0, into `out` (resized).
    pub(crate) fn apply(&self, hsv: &HsvImage, out: &mut Plane) {
        out.resize(hsv.width(), hsv.height());
        for (m, &p) in out.data_mut().iter_mut().zip(hsv.pixels()) {
            *m = if self.contains(p) { 255 } else { 0 };
        }
    }
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;

    #[test]
    fn bounds_are_inclusive() {
        let mask = HsvMask::new(60, 32, 200).unwrap();
        let px = |s, v| Hsv { h: 10, s, v };
        assert!(mask.contains(px(60, 32)));
        assert!(mask.contains(px(255, 200)));
        assert!(!mask.contains(px(59, 100)));
        assert!(!mask.contains(px(100, 31)));
        assert!(!mask.contains(px(100, 201)));
        assert_eq!(
            HsvMask::new(0, 100, 99),
            Err(VisionError::MaskRange {
                v_min: 100,
                v_max: 99
            })
        );
    }
}
