use proptest::prelude::*;

use super::*;
use crate::vision::mean_shift;

/// 255·exp(-½ (u²/σ_long² + v²/σ_short²)) in axes turned by `phi_rad` (from +x toward +y), rounded.
fn gaussian_blob(size: (usize, usize), center: (f64, f64), sigma: (f64, f64), phi_rad: f64) -> Plane {
    let mut plane = Plane::new(size.0, size.1);
    let (sin, cos) = phi_rad.sin_cos();
    for (i, p) in plane.data_mut().iter_mut().enumerate() {
        let (dx, dy) = ((i % size.0) as f64 - center.0, (i / size.0) as f64 - center.1);
        let (u, v) = (dx * cos + dy * sin, -dx * sin + dy * cos);
        *p = (255.0 * (-0.5 * (u * u / (sigma.0 * sigma.0) + v * v / (sigma.1 * sigma.1))).exp()).round()
            as u8;
    }
    plane
}

/// Reference: centroid and covariance eigen-decomposition of the whole plane, summed pixel by pixel.
struct Spread {
    centroid: (f64, f64),
    sigma_long: f64,
    sigma_short: f64,
    phi_deg: f64,
}

fn spread(plane: &Plane) -> Spread {
    let (mut m, mut sx, mut sy) = (0.0, 0.0, 0.0);
    let pixels = || {
        plane.data().iter().enumerate().map(|(i, &p)| {
            (
                (i % plane.width()) as f64,
                (i / plane.width()) as f64,
                f64::from(p),
            )
        })
    };
    for (x, y, p) in pixels() {
        (m, sx, sy) = (m + p, sx + p * x, sy + p * y);
    }
    let (cx, cy) = (sx / m, sy / m);
    let (mut xx, mut xy, mut yy) = (0.0, 0.0, 0.0);
    for (x, y, p) in pixels() {
        (xx, xy, yy) = (
            xx + p * (x - cx).powi(2),
            xy + p * (x - cx) * (y - cy),
            yy + p * (y - cy).powi(2),
        );
    }
    let (xx, xy, yy) = (xx / m, xy / m, yy / m);
    let root = ((xx - yy).powi(2) + 4.0 * xy * xy).sqrt();
    Spread {
        centroid: (cx, cy),
        sigma_long: ((xx + yy + root) / 2.0).sqrt(),
        sigma_short: ((xx + yy - root) / 2.0).max(0.0).sqrt(),
        phi_deg: (0.5 * (2.0 * xy).atan2(xx - yy)).to_degrees(),
    }
}

/// Difference of two angles modulo 180°.
fn angle_error_deg(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(180.0);
    d.min(180.0 - d)
}

fn inside(window: Rect, plane: &Plane) -> bool {
    !window.is_empty()
        && window.x >= 0
        && window.y >= 0
        && (window.x + window.width) as usize <= plane.width()
        && (window.y + window.height) as usize <= plane.height()
}

#[test]
fn axis_aligned_blob_as_cv2() {
    // cv2.CamShift on the same blob (numpy-rendered), cv2 4.14: ((100, 80), (23.89036, 47.780632), 90),
    // window (75, 67, 50, 26). Long axis along x: angle 90° and the long axis in `height`.
    let plane = gaussian_blob((200, 160), (100.0, 80.0), (12.0, 6.0), 0.0);
    let result = cam_shift(&plane, Rect::new(60, 50, 80, 60), TermCriteria::default()).unwrap();
    let rect = result.rect().unwrap();
    assert_eq!(
        (rect.center_x, rect.center_y, rect.angle_deg),
        (100.0, 80.0, 90.0)
    );
    assert!(
        (rect.width - 23.89036).abs() < 1e-4 && (rect.height - 47.780632).abs() < 1e-4,
        "{rect:?}"
    );
    assert_eq!(result.window(), Rect::new(75, 67, 50, 26));
}

#[test]
fn no_mass_is_lost_with_the_padded_window() {
    let plane = Plane::new(64, 48);
    let result = cam_shift(&plane, Rect::new(-5, 40, 30, 30), TermCriteria::default()).unwrap();
    // Clipped to (0, 40, 25, 8), then padded and cut at the image.
    assert_eq!(
        result,
        CamShift::Lost {
            window: Rect::new(0, 30, 45, 18)
        }
    );
    assert_eq!(result.rect(), None);
}

#[test]
fn empty_window_is_an_error() {
    let plane = Plane::new(8, 8);
    let error = cam_shift(&plane, Rect::new(0, 0, 0, 5), TermCriteria::default());
    assert_eq!(error, Err(VisionError::EmptyWindow { width: 0, height: 5 }));
}

proptest! {
    /// Mean shift ends with the window centred on the blob's centroid (within the half pixel its
    /// rounding allows), from a start that overlaps the blob.
    #[test]
    fn mean_shift_converges_to_the_centroid(
        center in (60.0f64..140.0, 50.0f64..110.0),
        sigma in (3.0f64..10.0, 3.0f64..10.0),
        phi in 0.0f64..std::f64::consts::PI,
        offset in (-12i32..12, -12i32..12),
    ) {
        let plane = gaussian_blob((200, 160), center, sigma, phi);
        let side = 80;
        let start = Rect::new(center.0 as i32 - side / 2 + offset.0, center.1 as i32 - side / 2 + offset.1, side, side);
        let criteria = TermCriteria::new(Some(50), Some(1.0)).unwrap();
        let shifted = mean_shift(&plane, start, criteria).unwrap();
        prop_assert!(shifted.iterations < 50);
        let truth = spread(&plane).centroid;
        let w = shifted.window;
        prop_assert!((f64::from(w.x) + f64::from(w.width) / 2.0 - truth.0).abs() <= 0.5 + 1e-6, "{w:?} {truth:?}");
        prop_assert!((f64::from(w.y) + f64::from(w.height) / 2.0 - truth.1).abs() <= 0.5 + 1e-6, "{w:?} {truth:?}");
    }

    /// CAMShift's box is the blob's covariance: axes 4σ of the second moments, angle 90° + the long axis
    /// direction, centred within a pixel of the centroid.
    #[test]
    fn box_matches_the_covariance(
        center in (90.0f64..110.0, 70.0f64..90.0),
        sigma_long in 6.0f64..14.0,
        aspect in 1.5f64..3.0,
        phi in 0.0f64..std::f64::consts::PI,
    ) {
        let plane = gaussian_blob((200, 160), center, (sigma_long, sigma_long / aspect), phi);
        let start = Rect::new(center.0 as i32 - 55, center.1 as i32 - 55, 110, 110);
        let result = cam_shift(&plane, start, TermCriteria::default()).unwrap();
        let rect = result.rect().unwrap();
        let truth = spread(&plane);
        prop_assert!((f64::from(rect.height) / (4.0 * truth.sigma_long) - 1.0).abs() < 1e-4, "{rect:?}");
        prop_assert!((f64::from(rect.width) / (4.0 * truth.sigma_short) - 1.0).abs() < 1e-4, "{rect:?}");
        prop_assert!(angle_error_deg(f64::from(rect.angle_deg), 90.0 + truth.phi_deg) < 0.01, "{rect:?}");
        prop_assert!((truth.sigma_long / sigma_long - 1.0).abs() < 0.05);
        prop_assert!((f64::from(rect.center_x) - truth.centroid.0).abs() <= 1.0);
        prop_assert!((f64::from(rect.center_y) - truth.centroid.1).abs() <= 1.0);
    }

    /// Whatever the input, the next window is inside the image and nothing is NaN.
    #[test]
    fn windows_stay_inside_the_image(
        size in (1usize..90, 1usize..70),
        dots in proptest::collection::vec((0usize..90, 0usize..70, 1u8..=255), 0..40),
        window in (-100i32..150, -100i32..150, 1i32..200, 1i32..200),
    ) {
        let mut plane = Plane::new(size.0, size.1);
        for (x, y, p) in dots {
            if x < size.0 && y < size.1 {
                plane.data_mut()[y * size.0 + x] = p;
            }
        }
        let start = Rect::new(window.0, window.1, window.2, window.3);
        let result = cam_shift(&plane, start, TermCriteria::default()).unwrap();
        prop_assert!(inside(result.window(), &plane), "{result:?}");
        if let Some(rect) = result.rect() {
            let values = [rect.center_x, rect.center_y, rect.width, rect.height, rect.angle_deg];
            prop_assert!(values.iter().all(|v| v.is_finite()), "{rect:?}");
            prop_assert!((0.0..180.0).contains(&rect.angle_deg) && rect.width <= rect.height);
        }
        // And again from where it left off, as a tracker does.
        let again = cam_shift(&plane, result.window(), TermCriteria::default()).unwrap();
        prop_assert!(inside(again.window(), &plane), "{again:?}");
    }
}
