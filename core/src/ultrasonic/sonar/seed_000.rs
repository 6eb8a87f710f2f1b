//! Seed 000's own formulas, kept verbatim for comparison. Do not use them for measurements.
//!
//! - Eq. 3, `D = sqrt((d1² + d2² - 2·d1·d2·cos θ)/2)`, applies the law of cosines to the two ranges as if
//!   they were sides meeting at the angle θ between the sensor axes. That gives the distance between two
//!   points on the two axes (divided by √2), not the distance to the object: for an object 0.5 m straight
//!   ahead (d1 = d2 = 0.5099 m, L = 0.2 m) it returns 0.0941 m instead of 0.5 m. The right answer,
//!   from the two range circles, is `D² = (d1² + d2²)/2 - L²/4`, and θ plays no part in it.
//! - Its `deltaD = sqrt(res² + (L·sin θ)²)` is a constant (0.0519 m for L = 0.2 m, θ = 15°), whatever the
//!   distance: it is not eq. 4 evaluated at any point.

/// Seed 000 eq. 3 (and its Arduino `D`), `theta_rad` the angle between the sensor axes.
pub(crate) fn distance_eq3_m(d1_m: f64, d2_m: f64, theta_rad: f64) -> f64 {
    ((d1_m.powi(2) + d2_m.powi(2) - 2.0 * d1_m * d2_m * theta_rad.cos()) / 2.0)
        .max(0.0)
        .sqrt()
}

/// Seed 000's Arduino `deltaD = sqrt(resolutionError² + (sensorDistance·sin θ)²)`.
pub fn delta_d_code_m(resolution_m: f64, baseline_m: f64, theta_rad: f64) -> f64 {
    resolution_m.hypot(baseline_m * theta_rad.sin())
}

/// Seed 000 eq. 4 applied to its eq. 3: first-order propagation of Δd (each sensor) and Δθ.
/// `None` where eq. 3 gives 0 (its partials are undefined there).
pub fn delta_d_eq4_m(
    d1_m: f64,
    d2_m: f64,
    theta_rad: f64,
    delta_d_m: f64,
    delta_theta_rad: f64,
) -> Option<f64> {
    let distance = distance_eq3_m(d1_m, d2_m, theta_rad);
    if distance <= 0.0 {
        return None;
    }
    let cos = theta_rad.cos();
    let by_d1 = (d1_m - d2_m * cos) / (2.0 * distance);
    let by_d2 = (d2_m - d1_m * cos) / (2.0 * distance);
    let by_theta = d1_m * d2_m * theta_rad.sin() / (2.0 * distance);
    let terms = [by_d1 * delta_d_m, by_d2 * delta_d_m, by_theta * delta_theta_rad];
    Some(terms.iter().map(|term| term * term).sum::<f64>().sqrt())
}
