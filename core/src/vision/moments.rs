//! Image moments of a window of the back-projection, `cv::moments(prob(window))`: OpenCV sums 8-bit
//! pixels per 32x32 tile in integers and adds the tiles in double; every partial sum is an integer below
//! 2^53 for frames up to 1920x1080, so that double sum is exact and equals the exact integer sum computed
//! here (in `u64`, which cannot overflow for sides up to [`super::MAX_SIDE_PX`]). Central moments use
//! OpenCV's own formulas (`completeMomentState`), operation for operation.

use super::{Plane, Rect};

/// Raw moments up to second order, coordinates relative to the window's top-left pixel.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Moments {
    pub m00: f64,
    pub m10: f64,
    pub m01: f64,
    pub m20: f64,
    pub m11: f64,
    pub m02: f64,
}

/// Second-order moments about the centroid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CentralMoments {
    pub mu20: f64,
    pub mu11: f64,
    pub mu02: f64,
}

/// Rows longer than this are summed in pieces so the per-piece `Σ p·x` stays in `u32`.
const PIECE_PX: usize = 1024;

impl Moments {
    /// All moments of `plane` inside `window` (clipped to the plane).
    pub(crate) fn of(plane: &Plane, window: Rect) -> Self {
        let [m00, m10, m01, m20, m11, m02] = sums::<true>(plane, window);
        Self {
            m00: m00 as f64,
            m10: m10 as f64,
            m01: m01 as f64,
            m20: m20 as f64,
            m11: m11 as f64,
            m02: m02 as f64,
        }
    }

    /// Only `m00`, `m10`, `m01` (the others 0): all mean shift needs, at a third of the cost.
    pub(crate) fn first_order(plane: &Plane, window: Rect) -> Self {
        let [m00, m10, m01, ..] = sums::<false>(plane, window);
        Self {
            m00: m00 as f64,
            m10: m10 as f64,
            m01: m01 as f64,
            ..Self::default()
        }
    }

    /// `mu20 = m20 - m10·cx`, `mu11 = m11 - m10·cy`, `mu02 = m02 - m01·cy` with `cx = m10·(1/m00)`:
    /// OpenCV's expressions, so the rounding is the same (not the algebraically equal alternatives).
    pub(crate) fn central(&self) -> CentralMoments {
        let inv_m00 = if self.m00.abs() > f64::EPSILON {
            1.0 / self.m00
        } else {
            0.0
        };
        let (cx, cy) = (self.m10 * inv_m00, self.m01 * inv_m00);
        CentralMoments {
            mu20: self.m20 - self.m10 * cx,
            mu11: self.m11 - self.m10 * cy,
            mu02: self.m02 - self.m01 * cy,
        }
    }
}

/// `[m00, m10, m01, m20, m11, m02]` as exact integers; the second-order ones only when `SECOND`.
fn sums<const SECOND: bool>(plane: &Plane, window: Rect) -> [u64; 6] {
    let window = window.intersect(Rect::frame(plane.width(), plane.height()));
    let top = u64::try_from(window.y).unwrap_or(0);
    let mut m = [0u64; 6];
    for (y, row) in plane.rows_in(window) {
        let y = y as u64 - top;
        let (mut s0, mut s1, mut s2) = (0u64, 0u64, 0u64);
        for (piece, pixels) in row.chunks(PIECE_PX).enumerate() {
            let (p0, p1) = pixels.iter().zip(0u32..).fold((0u32, 0u32), |(p0, p1), (&p, x)| {
                (p0 + u32::from(p), p1 + u32::from(p) * x)
            });
            let offset = (piece * PIECE_PX) as u64;
            s0 += u64::from(p0);
            s1 += u64::from(p1) + offset * u64::from(p0);
        }
        if SECOND {
            s2 = row.iter().zip(0u64..).map(|(&p, x)| u64::from(p) * x * x).sum();
        }
        m[0] += s0;
        m[1] += s1;
        m[2] += y * s0;
        m[3] += s2;
        m[4] += y * s1;
        m[5] += y * y * s0;
    }
    m
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use proptest::prelude::*;

    use super::*;

    #[test]
    fn hand_checked_two_pixels() {
        let mut plane = Plane::new(4, 3);
        plane.data_mut()[4 + 1] = 10; // (1, 1)
        plane.data_mut()[2 * 4 + 3] = 30; // (3, 2)
        let m = Moments::of(&plane, Rect::new(1, 1, 3, 2));
        assert_eq!((m.m00, m.m10, m.m01), (40.0, 60.0, 30.0));
        assert_eq!((m.m20, m.m11, m.m02), (120.0, 60.0, 30.0));
        let c = m.central();
        // cx = 1.5, cy = 0.75: mu20 = 120 - 90, mu11 = 60 - 45, mu02 = 30 - 22.5.
        assert_eq!((c.mu20, c.mu11, c.mu02), (30.0, 15.0, 7.5));
        assert_eq!(Moments::first_order(&plane, Rect::new(1, 1, 3, 2)).m10, 60.0);
    }

    proptest! {
        /// Against the definition summed in `f64` pixel by pixel, including rows longer than a piece.
        #[test]
        fn equal_the_definition(
            width in 1usize..1100,
            height in 1usize..4,
            seed in any::<u64>(),
            window in (0i32..50, 0i32..3, 1i32..1200, 1i32..4),
        ) {
            let mut plane = Plane::new(width, height);
            let mut rng = crate::rng::Rng::new(seed);
            for p in plane.data_mut() {
                *p = (rng.next_u64() % 256) as u8;
            }
            let window = Rect::new(window.0, window.1, window.2, window.3);
            let m = Moments::of(&plane, window);
            let clipped = window.intersect(Rect::frame(width, height));
            let (xs, ys) = clipped.ranges();
            let mut want = [0.0f64; 6];
            for y in ys.clone() {
                for x in xs.clone() {
                    let p = f64::from(plane.row(y)[x]);
                    let (dx, dy) = ((x - xs.start) as f64, (y - ys.start) as f64);
                    for (w, term) in want.iter_mut().zip([1.0, dx, dy, dx * dx, dx * dy, dy * dy]) {
                        *w += p * term;
                    }
                }
            }
            prop_assert_eq!([m.m00, m.m10, m.m01, m.m20, m.m11, m.m02], want);
        }
    }
}
