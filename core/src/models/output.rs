//! What the models report, as plain data (both sides of the worker protocol use it), and the pure
//! maths on scores: softmax and top-k.

use serde::{Deserialize, Serialize};

use super::ssd::Corners;
use crate::vision::Rect;

/// Default number of labels reported (seed 004: top-3).
pub const DEFAULT_TOP: usize = 3;

/// Seed 002: a person is a detection of class person with score > 0.5.
pub const DEFAULT_THRESHOLD: f32 = 0.5;

/// One class and its probability.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Prediction {
    pub id: usize,
    pub label: String,
    pub prob: f32,
}

/// One detected object, box in frame pixels `x1, y1, x2, y2` (clamped to the frame).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Detection {
    pub label: String,
    pub class_id: usize,
    pub score: f32,
    pub box_xyxy_px: [f32; 4],
}

impl Detection {
    /// The box as whole pixels (corners truncated, at least 1x1).
    pub fn rect(&self) -> Rect {
        let [x1, y1, x2, y2] = self.box_xyxy_px;
        Rect::new(
            x1 as i32,
            y1 as i32,
            (x2 - x1).max(1.0) as i32,
            (y2 - y1).max(1.0) as i32,
        )
    }

    /// The part of a person box whose hues seed a CAMShift histogram: the torso (the middle half of the
    /// width, from 20 % to 70 % of the height), so the background beside the legs and around the head
    /// stays out. The page and `cobotsense experiment tracking-table` start their tracks here.
    pub fn torso(&self) -> Rect {
        let [x1, y1, x2, y2] = self.box_xyxy_px;
        let (w, h) = (x2 - x1, y2 - y1);
        Rect::new(
            (x1 + 0.25 * w).round() as i32,
            (y1 + 0.2 * h).round() as i32,
            (0.5 * w).round().max(1.0) as i32,
            (0.5 * h).round().max(1.0) as i32,
        )
    }

    /// Intersection over union of the two boxes.
    pub fn iou(&self, other: &Detection) -> f32 {
        let corners = |[x1, y1, x2, y2]: [f32; 4]| Corners {
            ymin: y1,
            xmin: x1,
            ymax: y2,
            xmax: x2,
        };
        corners(self.box_xyxy_px).iou(&corners(other.box_xyxy_px))
    }
}

/// Probabilities from logits, computed stably (max subtracted first).
pub fn softmax(logits: &[f32]) -> Vec<f32> {
    let max = logits.iter().copied().fold(f32::NEG_INFINITY, f32::max);
    let exp: Vec<f32> = logits.iter().map(|&l| (l - max).exp()).collect();
    let total: f32 = exp.iter().sum();
    exp.into_iter().map(|e| e / total).collect()
}

/// Indices of the `k` largest values, largest first (ties: lower index first). NaN counts as smallest.
pub fn top_k(values: &[f32], k: usize) -> Vec<usize> {
    let mut order: Vec<usize> = (0..values.len()).collect();
    let key = |i: usize| {
        if values[i].is_nan() {
            f32::NEG_INFINITY
        } else {
            values[i]
        }
    };
    order.sort_by(|&a, &b| key(b).total_cmp(&key(a)).then(a.cmp(&b)));
    order.truncate(k);
    order
}

/// One operator kind's share of a model's run (`Network::profile`): its name, how many nodes of the plan
/// it is, and their time per run, ms.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OpTime {
    pub kind: String,
    pub nodes: usize,
    pub ms_per_run: f64,
}

/// One node of the plan (`Network::profile`): its name in the model (tract joins the names of the ONNX
/// nodes it fused), its operator kind, what tract says of it (for a matrix product: m, k, n and the kernel
/// it picked) and its time per run, ms.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NodeTime {
    pub name: String,
    pub kind: String,
    pub detail: String,
    pub ms_per_run: f64,
}

/// Where a model's run goes: every operator kind, and the slowest nodes, each slowest first.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Profile {
    pub kinds: Vec<OpTime>,
    pub slowest: Vec<NodeTime>,
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn softmax_is_a_distribution_ordered_like_its_logits(
            logits in proptest::collection::vec(-80f32..80.0, 1..50)
        ) {
            let probs = softmax(&logits);
            prop_assert!((probs.iter().sum::<f32>() - 1.0).abs() < 1e-4);
            let best = top_k(&logits, 1)[0];
            prop_assert_eq!(top_k(&probs, 1)[0], best);
            prop_assert!(probs.iter().all(|p| (0.0..=1.0).contains(p)));
        }
    }

    #[test]
    fn top_k_sorts_descending_and_handles_short_input() {
        assert_eq!(top_k(&[0.1, 0.7, f32::NAN, 0.2], 3), [1, 3, 0]);
        assert_eq!(top_k(&[1.0], 3), [0]);
    }
}
