//! What the simulated TOF board's receivers hear, modelled on seed 003's figures: a channel (emitter
//! i -> receiver j) is heard only within a field of view that narrows with distance (Fig. 5) and a range
//! (about 70 cm, Figs. 4, 5); close in, its time carries a small near-field bias (Fig. 4's insert). An
//! unheard channel is sent as `0.00`, the firmware's "no edge", which the pipeline reads as `BadTime`.
//!
//! Field of view. α_E is the angle of the path E_i -> R_j off the emitter's axis (the emitter frame's +z),
//! α_R that of the path back off the receiver's axis (its face normal); the channel is heard while
//! (α_E + α_R)/2 ≤ θ_max(z), z = the receiver's axial distance in front of that emitter. For boards kept
//! parallel (Fig. 5a: the receiver moved sideways without re-orientation) α_E = α_R = θ, the figure's
//! angle. θ_max is Fig. 5b read against the initial (axial) distance, as the seed plots it: 71° up to
//! 10 cm, falling linearly to 44° at 40 cm, 44° beyond ("around 71° at short distances (up to 10 cm)
//! and lower than 44° for longer useful distances"; 45° is "quite the maximum" at its 41 cm).
//!
//! Range: no edge beyond 700 mm of path. Near field: the time reads long by b(d) = 1 mm · e^(-d/6 mm)
//! of distance d: 0.72 mm at 2 mm, 0.19 mm (1.9 %) at 10 mm, 0.036 mm (0.18 %) at 20 mm, 0.0067 mm
//! (0.02 %) at 30 mm: a non-linearity under 1 % above 2 cm and under 0.1 % above 30 cm (Fig. 4).

use nalgebra::{Isometry3, Point3, Vector3};

use crate::ultrasonic::tof::{Layout, PAIRS};

/// No edge beyond this path, mm (seed 003: "useful range is almost up to 70 cm").
pub const RANGE_MM: f64 = 700.0;
/// The widest half-angle, degrees, up to `WIDE_UNTIL_MM` of axial distance.
pub(crate) const WIDE_ANGLE_DEG: f64 = 71.0;
pub(crate) const WIDE_UNTIL_MM: f64 = 100.0;
/// The half-angle from `NARROW_FROM_MM` of axial distance on, degrees.
pub(crate) const NARROW_ANGLE_DEG: f64 = 44.0;
pub(crate) const NARROW_FROM_MM: f64 = 400.0;
/// The near-field bias at zero distance and its decay length, mm.
pub(crate) const NEAR_FIELD_BIAS_MM: f64 = 1.0;
pub(crate) const NEAR_FIELD_DECAY_MM: f64 = 6.0;

/// θ_max: the widest half-angle heard at `axial_mm` in front of an emitter, degrees.
pub fn max_angle_deg(axial_mm: f64) -> f64 {
    let fraction = ((axial_mm - WIDE_UNTIL_MM) / (NARROW_FROM_MM - WIDE_UNTIL_MM)).clamp(0.0, 1.0);
    WIDE_ANGLE_DEG + (NARROW_ANGLE_DEG - WIDE_ANGLE_DEG) * fraction
}

/// How much longer than `distance_mm` a heard channel's time reads, as a distance, mm.
pub fn near_field_bias_mm(distance_mm: f64) -> f64 {
    NEAR_FIELD_BIAS_MM * (-distance_mm.max(0.0) / NEAR_FIELD_DECAY_MM).exp()
}

/// Whether `receiver` (emitter frame, mm) facing along `receiver_axis` hears `emitter`.
pub(crate) fn hears(emitter: &Point3<f64>, receiver: &Point3<f64>, receiver_axis: &Vector3<f64>) -> bool {
    let path = receiver - emitter;
    let axial_mm = path.z;
    if !(axial_mm > 0.0 && path.norm() <= RANGE_MM) {
        return false;
    }
    let off_emitter = path.angle(&Vector3::z());
    let off_receiver = (-path).angle(receiver_axis);
    ((off_emitter + off_receiver) / 2.0).to_degrees() <= max_angle_deg(axial_mm)
}

/// Which of the nine channels (line order) the receiver board at `pose` hears.
pub(crate) fn heard_channels(layout: &Layout, pose: &Isometry3<f64>) -> [bool; PAIRS] {
    let receiver_axis = pose.rotation * Vector3::z();
    std::array::from_fn(|k| {
        hears(
            &layout.emitters[k / 3],
            &(pose * layout.receivers[k % 3]),
            &receiver_axis,
        )
    })
}
