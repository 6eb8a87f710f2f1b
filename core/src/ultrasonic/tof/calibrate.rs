//! Calibration of the TOF board: the speed of sound from a known distance (or from temperature, see
//! `sound`) and per-pair dead times from a known pose.

use nalgebra::Isometry3;

use super::geometry::{Layout, PAIRS};

/// True distances (mm) of the nine pairs at `pose`.
pub fn distances_at_mm(layout: &Layout, pose: &Isometry3<f64>) -> [f64; PAIRS] {
    std::array::from_fn(|k| (layout.emitters[k / 3] - pose * layout.receivers[k % 3]).norm())
}

/// Speed of sound (m/s) that best maps dead-time-corrected times (µs) to known distances (mm),
/// least squares through the origin: v = Σ L·t / Σ t². `None` without usable samples.
pub fn speed_from_known_distances_m_s(samples: &[([f64; PAIRS], [f64; PAIRS])]) -> Option<f64> {
    let (mut lt, mut tt) = (0.0, 0.0);
    for (times_us, distances_mm) in samples {
        for (t, l) in times_us.iter().zip(distances_mm) {
            if t.is_finite() && l.is_finite() && *t > 0.0 {
                lt += l * t;
                tt += t * t;
            }
        }
    }
    // mm/µs is km/s.
    (tt > 0.0).then(|| lt / tt * 1000.0)
}

/// Per-pair dead times (µs): mean of raw time minus flight time at `speed_m_s`, with the board held
/// at the known `pose`. `None` without samples.
pub fn dead_times_from_known_pose_us(
    layout: &Layout,
    raw_times_us: &[[f64; PAIRS]],
    pose: &Isometry3<f64>,
    speed_m_s: f64,
) -> Option<[f64; PAIRS]> {
    if raw_times_us.is_empty() || !speed_m_s.is_finite() || speed_m_s <= 0.0 {
        return None;
    }
    let flight_us = distances_at_mm(layout, pose).map(|l| l / (speed_m_s / 1000.0));
    let n = raw_times_us.len() as f64;
    Some(std::array::from_fn(|k| {
        raw_times_us.iter().map(|t| t[k] - flight_us[k]).sum::<f64>() / n
    }))
}
