//! SSD box decoding (the TF Object Detection API's faster-rcnn box coder): raw offsets against an
//! anchor -> normalised corners.

use super::Anchor;

/// A box in normalised image coordinates: `ymin, xmin, ymax, xmax` (the TF order).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Corners {
    pub ymin: f32,
    pub xmin: f32,
    pub ymax: f32,
    pub xmax: f32,
}

impl Corners {
    pub fn from_slice(v: &[f32]) -> Self {
        Self {
            ymin: v[0],
            xmin: v[1],
            ymax: v[2],
            xmax: v[3],
        }
    }

    pub(crate) fn area(&self) -> f32 {
        (self.ymax - self.ymin) * (self.xmax - self.xmin)
    }

    /// Intersection over union, as the reference computes it (a tiny epsilon keeps empty boxes at 0).
    pub(crate) fn iou(&self, other: &Corners) -> f32 {
        let h = (self.ymax.min(other.ymax) - self.ymin.max(other.ymin)).max(0.0);
        let w = (self.xmax.min(other.xmax) - self.xmin.max(other.xmin)).max(0.0);
        let inter = h * w;
        inter / (self.area() + other.area() - inter + 1e-12)
    }
}

/// `encoded` = `ty, tx, th, tw`; `scales` = y, x, h, w divisors (10, 10, 5, 5 for SSD).
pub fn decode_box(encoded: &[f32], anchor: &Anchor, scales: [f32; 4]) -> Corners {
    let y = encoded[0] / scales[0] * anchor.h + anchor.y;
    let x = encoded[1] / scales[1] * anchor.w + anchor.x;
    let h = (encoded[2] / scales[2]).exp() * anchor.h;
    let w = (encoded[3] / scales[3]).exp() * anchor.w;
    Corners {
        ymin: y - h / 2.0,
        xmin: x - w / 2.0,
        ymax: y + h / 2.0,
        xmax: x + w / 2.0,
    }
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;

    #[test]
    fn zero_offsets_give_the_anchor_itself() {
        let anchor = Anchor {
            y: 0.5,
            x: 0.25,
            h: 0.2,
            w: 0.1,
        };
        let b = decode_box(&[0.0; 4], &anchor, [10.0, 10.0, 5.0, 5.0]);
        assert_eq!((b.ymin, b.xmin, b.ymax, b.xmax), (0.4, 0.2, 0.6, 0.3));
        assert!((b.iou(&b) - 1.0).abs() < 1e-6);
    }
}
