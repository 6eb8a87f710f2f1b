//! Integer pixel rectangles, OpenCV's `cv::Rect`: search windows and ROIs, their intersection (`a & b`)
//! and overlap (IoU).

/// `x, y` is the top-left pixel; `width x height` pixels. May reach outside a frame until clipped.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash)]
pub struct Rect {
    pub x: i32,
    pub y: i32,
    pub width: i32,
    pub height: i32,
}

impl Rect {
    pub const fn new(x: i32, y: i32, width: i32, height: i32) -> Self {
        Self { x, y, width, height }
    }

    /// The whole of a `width x height` frame (sides are at most [`super::MAX_SIDE_PX`], so they fit).
    pub(crate) fn frame(width: usize, height: usize) -> Self {
        Self::new(0, 0, side(width), side(height))
    }

    /// OpenCV's `Rect::empty()`: no pixels.
    pub const fn is_empty(&self) -> bool {
        self.width <= 0 || self.height <= 0
    }

    pub fn area_px(&self) -> i64 {
        if self.is_empty() {
            0
        } else {
            i64::from(self.width) * i64::from(self.height)
        }
    }

    /// OpenCV's `a & b`: the common part, or the all-zero rect when there is none.
    pub fn intersect(&self, other: Rect) -> Rect {
        if self.is_empty() || other.is_empty() {
            return Rect::default();
        }
        let (x0, y0) = (self.x.max(other.x), self.y.max(other.y));
        let x1 = self.right().min(other.right());
        let y1 = self.bottom().min(other.bottom());
        if x1 <= i64::from(x0) || y1 <= i64::from(y0) {
            return Rect::default();
        }
        // Both sides are at most the smaller rect's, so they fit in i32.
        Rect::new(x0, y0, (x1 - i64::from(x0)) as i32, (y1 - i64::from(y0)) as i32)
    }

    /// The smallest rect holding both; an empty one adds nothing.
    pub(crate) fn union(&self, other: Rect) -> Rect {
        if other.is_empty() {
            return *self;
        }
        if self.is_empty() {
            return other;
        }
        let (x0, y0) = (self.x.min(other.x), self.y.min(other.y));
        let x1 = self.right().max(other.right());
        let y1 = self.bottom().max(other.bottom());
        let fit = |v: i64| i32::try_from(v).unwrap_or(i32::MAX);
        Rect::new(x0, y0, fit(x1 - i64::from(x0)), fit(y1 - i64::from(y0)))
    }

    /// Whether every pixel of `other` is in this rect (an empty `other` always is).
    pub(crate) fn contains(&self, other: Rect) -> bool {
        other.is_empty()
            || (self.x <= other.x
                && self.y <= other.y
                && other.right() <= self.right()
                && other.bottom() <= self.bottom())
    }

    /// Grown by `margin` px on each side, then cut to `frame`.
    pub(crate) fn grown(&self, margin: i32, frame: Rect) -> Rect {
        let widen = |v: i32| v.saturating_add(margin.saturating_mul(2));
        Rect::new(
            self.x.saturating_sub(margin),
            self.y.saturating_sub(margin),
            widen(self.width),
            widen(self.height),
        )
        .intersect(frame)
    }

    /// Intersection over union, 0 when either is empty.
    pub fn iou(&self, other: Rect) -> f64 {
        let common = self.intersect(other).area_px();
        let union = self.area_px() + other.area_px() - common;
        if union <= 0 {
            0.0
        } else {
            common as f64 / union as f64
        }
    }

    fn right(&self) -> i64 {
        i64::from(self.x) + i64::from(self.width)
    }

    fn bottom(&self) -> i64 {
        i64::from(self.y) + i64::from(self.height)
    }

    /// The pixel ranges of a rect that lies inside a frame (after [`Rect::intersect`] with it).
    pub(crate) fn ranges(&self) -> (std::ops::Range<usize>, std::ops::Range<usize>) {
        let start = |v: i32| usize::try_from(v).unwrap_or(0);
        let (x, y) = (start(self.x), start(self.y));
        let (w, h) = (start(self.width), start(self.height));
        (x..x + w, y..y + h)
    }
}

fn side(px: usize) -> i32 {
    i32::try_from(px).unwrap_or(i32::MAX)
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use proptest::prelude::*;

    use super::*;

    #[test]
    fn union_contains_and_grown() {
        let (a, b) = (Rect::new(10, 10, 20, 20), Rect::new(25, 0, 10, 15));
        assert_eq!(a.union(b), Rect::new(10, 0, 25, 30));
        assert_eq!(a.union(Rect::default()), a);
        assert!(a.union(b).contains(a) && a.union(b).contains(b));
        assert!(!a.contains(b) && a.contains(Rect::new(10, 10, 20, 20)) && a.contains(Rect::default()));
        let frame = Rect::frame(640, 480);
        assert_eq!(a.grown(16, frame), Rect::new(0, 0, 46, 46));
        assert_eq!(
            Rect::new(600, 450, 30, 20).grown(16, frame),
            Rect::new(584, 434, 56, 46)
        );
    }

    #[test]
    fn intersection_like_opencv() {
        let a = Rect::new(10, 10, 20, 20);
        assert_eq!(a.intersect(Rect::new(20, 0, 100, 15)), Rect::new(20, 10, 10, 5));
        assert_eq!(a.intersect(Rect::new(30, 10, 5, 5)), Rect::default());
        assert_eq!(a.intersect(Rect::new(-5, -5, 0, 50)), Rect::default());
        assert_eq!(
            Rect::new(-10, -10, 15, 15).intersect(Rect::frame(640, 480)),
            Rect::new(0, 0, 5, 5)
        );
    }

    #[test]
    fn iou_of_half_overlap() {
        let a = Rect::new(0, 0, 10, 10);
        assert_eq!(a.iou(a), 1.0);
        assert!((a.iou(Rect::new(5, 0, 10, 10)) - 50.0 / 150.0).abs() < 1e-12);
        assert_eq!(a.iou(Rect::new(20, 0, 10, 10)), 0.0);
    }

    proptest! {
        /// Against a pixel-counting reference.
        #[test]
        fn intersection_counts_common_pixels(
            a in (-20i32..20, -20i32..20, -5i32..25, -5i32..25),
            b in (-20i32..20, -20i32..20, -5i32..25, -5i32..25),
        ) {
            let (a, b) = (Rect::new(a.0, a.1, a.2, a.3), Rect::new(b.0, b.1, b.2, b.3));
            let inside = |r: &Rect, x: i32, y: i32| {
                !r.is_empty() && x >= r.x && x < r.x + r.width && y >= r.y && y < r.y + r.height
            };
            let common = (-20..45)
                .flat_map(|y| (-20..45).map(move |x| (x, y)))
                .filter(|&(x, y)| inside(&a, x, y) && inside(&b, x, y))
                .count() as i64;
            let c = a.intersect(b);
            prop_assert_eq!(c.area_px(), common);
            prop_assert!(common > 0 || c == Rect::default());
        }
    }
}
