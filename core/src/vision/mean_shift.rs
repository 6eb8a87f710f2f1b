//! Mean shift on the back-projection, `cv::meanShift`: move the window to the centroid of the mass under
//! it until it moves less than `eps` or `max_iter` steps are done, the window clipped to the image.

use super::{Moments, Plane, Rect, VisionError};

/// When to stop, OpenCV's `TermCriteria` resolved as `meanShift` does: at most `max_iter` steps
/// (`COUNT`; 100 when not given) and stop early once a step moves the window by `dx² + dy² <
/// round(eps²)` px² (`EPS`; eps = 1 when not given).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TermCriteria {
    max_iter: u32,
    eps_squared_px2: i64,
}

impl Default for TermCriteria {
    /// The camshift recipe's `EPS | COUNT, 10, 1`.
    fn default() -> Self {
        Self {
            max_iter: 10,
            eps_squared_px2: 1,
        }
    }
}

impl TermCriteria {
    pub fn new(max_iter: Option<u32>, eps_px: Option<f64>) -> Result<Self, VisionError> {
        if max_iter == Some(0) {
            return Err(VisionError::MaxIterations);
        }
        let eps_px = eps_px.unwrap_or(1.0);
        if !(eps_px.is_finite() && eps_px >= 0.0) {
            return Err(VisionError::Epsilon(eps_px));
        }
        Ok(Self {
            max_iter: max_iter.unwrap_or(100),
            eps_squared_px2: (eps_px * eps_px).round_ties_even() as i64,
        })
    }

    pub fn max_iter(&self) -> u32 {
        self.max_iter
    }
}

/// Where mean shift left the window.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MeanShift {
    /// Inside the image.
    pub window: Rect,
    /// OpenCV's return value: the steps that moved the window by at least `eps` (`max_iter` when it did
    /// not converge).
    pub iterations: u32,
}

/// OpenCV's `cvRound`: nearest, ties to even.
pub(crate) fn round_px(value: f64) -> i32 {
    value.round_ties_even() as i32
}

/// `cv::meanShift(prob, window, criteria)`.
pub fn mean_shift(prob: &Plane, window: Rect, criteria: TermCriteria) -> Result<MeanShift, VisionError> {
    mean_shift_reading(prob, window, criteria, &mut Rect::default())
}

/// [`mean_shift`], also growing `read` to hold every window whose pixels it read.
pub(crate) fn mean_shift_reading(
    prob: &Plane,
    window: Rect,
    criteria: TermCriteria,
    read: &mut Rect,
) -> Result<MeanShift, VisionError> {
    if window.is_empty() {
        return Err(VisionError::EmptyWindow {
            width: window.width,
            height: window.height,
        });
    }
    let frame = Rect::frame(prob.width(), prob.height());
    // OpenCV centres on the clipped *input* window's size throughout.
    let half_width = f64::from(window.intersect(frame).width) * 0.5;
    let half_height = f64::from(window.intersect(frame).height) * 0.5;
    let mut current = window;
    let mut iterations = 0;
    while iterations < criteria.max_iter {
        current = current.intersect(frame);
        if current == Rect::default() {
            current.x = frame.width / 2;
            current.y = frame.height / 2;
        }
        current.width = current.width.max(1);
        current.height = current.height.max(1);
        *read = read.union(current);
        let m = Moments::first_order(prob, current);
        if m.m00.abs() < f64::EPSILON {
            break;
        }
        let dx = round_px(m.m10 / m.m00 - half_width);
        let dy = round_px(m.m01 / m.m00 - half_height);
        let nx = (current.x + dx).max(0).min(frame.width - current.width);
        let ny = (current.y + dy).max(0).min(frame.height - current.height);
        let (dx, dy) = (i64::from(nx - current.x), i64::from(ny - current.y));
        current.x = nx;
        current.y = ny;
        if dx * dx + dy * dy < criteria.eps_squared_px2 {
            break;
        }
        iterations += 1;
    }
    Ok(MeanShift {
        window: current,
        iterations,
    })
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;

    #[test]
    fn criteria_resolve_as_opencv() {
        assert_eq!(
            TermCriteria::new(None, None),
            Ok(TermCriteria {
                max_iter: 100,
                eps_squared_px2: 1
            })
        );
        assert_eq!(
            TermCriteria::new(Some(10), Some(1.0)),
            Ok(TermCriteria::default())
        );
        // round(eps²): 0.49 -> 0 (stop only when the window stays put), 2.25 -> 2.
        assert_eq!(TermCriteria::new(Some(5), Some(0.7)).unwrap().eps_squared_px2, 0);
        assert_eq!(TermCriteria::new(Some(5), Some(1.5)).unwrap().eps_squared_px2, 2);
        assert_eq!(TermCriteria::new(Some(0), None), Err(VisionError::MaxIterations));
        assert!(matches!(
            TermCriteria::new(None, Some(f64::NAN)),
            Err(VisionError::Epsilon(_))
        ));
        assert_eq!(
            TermCriteria::new(None, Some(-1.0)),
            Err(VisionError::Epsilon(-1.0))
        );
    }

    #[test]
    fn window_outside_the_image_restarts_at_its_centre() {
        // OpenCV: an input window that misses the image becomes a 1x1 window at the image centre.
        let mut prob = Plane::new(20, 10);
        prob.data_mut()[5 * 20 + 10] = 200;
        let shifted = mean_shift(&prob, Rect::new(100, 100, 5, 5), TermCriteria::default()).unwrap();
        assert_eq!(
            shifted,
            MeanShift {
                window: Rect::new(10, 5, 1, 1),
                iterations: 0
            }
        );
    }
}
