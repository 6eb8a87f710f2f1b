//! The tracked object's box, OpenCV's `cv::RotatedRect`: centre, size and angle, and its corners for
//! drawing (`RotatedRect::points`).

/// `height` is the long axis (CAMShift's length), `width` the short one; `angle_deg` in 0..180 turns the
/// box as OpenCV draws it (`cv2.ellipse(img, rect)`, `cv2.boxPoints(rect)`).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct RotatedRect {
    pub center_x: f32,
    pub center_y: f32,
    pub width: f32,
    pub height: f32,
    pub angle_deg: f32,
}

impl RotatedRect {
    /// The four corners in OpenCV's order (`cv2.boxPoints`), each `[x, y]` in pixels.
    pub fn corners(&self) -> [[f32; 2]; 4] {
        let angle = f64::from(self.angle_deg).to_radians();
        let b = angle.cos() as f32 * 0.5;
        let a = angle.sin() as f32 * 0.5;
        let (cx, cy) = (self.center_x, self.center_y);
        let p0 = [
            cx - a * self.height - b * self.width,
            cy + b * self.height - a * self.width,
        ];
        let p1 = [
            cx + a * self.height - b * self.width,
            cy - b * self.height - a * self.width,
        ];
        [
            p0,
            p1,
            [2.0 * cx - p0[0], 2.0 * cy - p0[1]],
            [2.0 * cx - p1[0], 2.0 * cy - p1[1]],
        ]
    }
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;

    #[test]
    fn corners_like_box_points() {
        // cv2.boxPoints(((544.5, 250.5), (45.652225, 83.706665), 161.735779)), cv2 4.14.
        let rect = RotatedRect {
            center_x: 544.5,
            center_y: 250.5,
            width: 45.652225,
            height: 83.706665,
            angle_deg: 161.735_78,
        };
        let want = [
            [553.0593, 203.6015],
            [579.29297, 283.09113],
            [535.9407, 297.3985],
            [509.707, 217.90887],
        ];
        for (got, want) in rect.corners().iter().zip(want) {
            assert!(
                (got[0] - want[0]).abs() < 1e-3 && (got[1] - want[1]).abs() < 1e-3,
                "{got:?} vs {want:?}"
            );
        }
    }
}
