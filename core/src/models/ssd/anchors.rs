//! The TF Object Detection API's SSD anchors for a 300x300 input (`ssd_anchor_generator` with its
//! defaults as in the SSD-MobileNetV2 configs): 6 layers on 19, 10, 5, 3, 2, 1 grids, scales 0.2..0.95,
//! aspect ratios 1, 2, 1/2, 3, 1/3 plus one between this layer's scale and the next, and 3 boxes in the
//! lowest layer. 1917 anchors, ordered grid row, grid column, box, as the model's outputs are.
//! Computed in f32 like the generator; `core/tests/models.rs` checks them against the shipped anchors.

/// Feature map sizes of SSD-MobileNetV2 at 300x300.
const GRIDS: [usize; 6] = [19, 10, 5, 3, 2, 1];
const MIN_SCALE: f32 = 0.2;
const MAX_SCALE: f32 = 0.95;
const ASPECT_RATIOS: [f32; 5] = [1.0, 2.0, 0.5, 3.0, 0.3333];

/// An anchor box: centre and size, normalised to the image (y, x, h, w).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Anchor {
    pub y: f32,
    pub x: f32,
    pub h: f32,
    pub w: f32,
}

/// The 1917 anchors of a 300x300 SSD-MobileNetV2.
pub fn ssd300_anchors() -> Vec<Anchor> {
    let layers = GRIDS.len();
    let scale = |i: usize| match i {
        i if i < layers => MIN_SCALE + (MAX_SCALE - MIN_SCALE) * i as f32 / (layers - 1) as f32,
        _ => 1.0,
    };
    let mut anchors = Vec::with_capacity(1917);
    for (layer, &grid) in GRIDS.iter().enumerate() {
        let (s, next) = (scale(layer), scale(layer + 1));
        let boxes: Vec<(f32, f32)> = if layer == 0 {
            vec![(0.1, 1.0), (s, 2.0), (s, 0.5)]
        } else {
            let mut boxes: Vec<(f32, f32)> = ASPECT_RATIOS.iter().map(|&a| (s, a)).collect();
            boxes.push(((s * next).sqrt(), 1.0));
            boxes
        };
        let stride = 1.0 / grid as f32;
        let offset = 0.5 * stride;
        for row in 0..grid {
            for column in 0..grid {
                for &(box_scale, aspect) in &boxes {
                    let root = aspect.sqrt();
                    anchors.push(Anchor {
                        y: row as f32 * stride + offset,
                        x: column as f32 * stride + offset,
                        h: box_scale / root,
                        w: box_scale * root,
                    });
                }
            }
        }
    }
    anchors
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;

    #[test]
    fn there_are_1917_anchors_in_the_unit_square() {
        let anchors = ssd300_anchors();
        assert_eq!(anchors.len(), 1917);
        assert!(
            anchors
                .iter()
                .all(|a| (0.0..=1.0).contains(&a.x) && (0.0..=1.0).contains(&a.y))
        );
        let first = anchors[0];
        assert!((first.y - 0.5 / 19.0).abs() < 1e-7 && (first.h - 0.1).abs() < 1e-7);
    }
}
