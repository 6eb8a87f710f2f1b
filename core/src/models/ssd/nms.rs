//! Greedy non-maximum suppression: best score first, a box is kept unless it overlaps a kept one by
//! more than the IoU limit. Only boxes scoring above the threshold are considered.

use super::Corners;

/// A scored box before suppression.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Candidate {
    pub class_id: usize,
    pub score: f32,
    pub corners: Corners,
}

/// The kept candidates, best first.
pub fn non_max_suppression(mut candidates: Vec<Candidate>, threshold: f32, max_iou: f32) -> Vec<Candidate> {
    candidates.retain(|c| c.score > threshold);
    candidates.sort_by(|a, b| b.score.total_cmp(&a.score));
    let mut kept: Vec<Candidate> = Vec::new();
    for candidate in candidates {
        if kept.iter().all(|k| k.corners.iou(&candidate.corners) <= max_iou) {
            kept.push(candidate);
        }
    }
    kept
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;

    fn at(x: f32, score: f32) -> Candidate {
        Candidate {
            class_id: 1,
            score,
            corners: Corners {
                ymin: 0.0,
                xmin: x,
                ymax: 1.0,
                xmax: x + 1.0,
            },
        }
    }

    #[test]
    fn overlapping_weaker_boxes_are_dropped() {
        let kept = non_max_suppression(
            vec![at(0.1, 0.8), at(0.0, 0.9), at(5.0, 0.7), at(9.0, 0.4)],
            0.5,
            0.6,
        );
        assert_eq!(kept, [at(0.0, 0.9), at(5.0, 0.7)]);
    }
}
