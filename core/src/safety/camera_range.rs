//! The tracked person's distance from the camera by the pinhole model: a person of known height H that
//! spans h pixels on a camera with focal length f (pixels) stands at Z = f·H/h.

/// Assumed height of a standing adult (docs/safety.md: 1.7 m).
pub const PERSON_HEIGHT_M: f64 = 1.7;

/// Focal length in pixels of a camera whose image is `width_px` wide with horizontal field of view
/// `hfov_deg` (webcams do not report their intrinsics; ~60° is typical).
pub fn focal_px_from_hfov(width_px: f64, hfov_deg: f64) -> f64 {
    0.5 * width_px / (0.5 * hfov_deg.to_radians()).tan()
}

/// Distance (m) of a person `box_height_px` tall in the image; `None` for a box without height or a
/// focal length that is not positive.
pub fn person_distance_m(box_height_px: f64, focal_px: f64, person_height_m: f64) -> Option<f64> {
    (box_height_px > 0.0 && focal_px > 0.0 && person_height_m > 0.0)
        .then(|| focal_px * person_height_m / box_height_px)
}
