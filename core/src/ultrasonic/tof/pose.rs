//! A solved board pose `emitter_from_receiver` (p_E = R·p_R + t, mm) and its readable forms.

use nalgebra::{Isometry3, Rotation3, Vector3};

/// Angles of R = Rz(yaw)·Ry(pitch)·Rx(roll), degrees, each wrapped to (-180°, 180°].
pub fn roll_pitch_yaw_deg(rotation: &Rotation3<f64>) -> [f64; 3] {
    let (roll, pitch, yaw) = rotation.euler_angles();
    [roll, pitch, yaw].map(|angle| wrap_deg(angle.to_degrees()))
}

/// The rotation for (roll, pitch, yaw) in degrees.
pub(crate) fn rotation_from_rpy_deg([roll, pitch, yaw]: [f64; 3]) -> Rotation3<f64> {
    Rotation3::from_euler_angles(roll.to_radians(), pitch.to_radians(), yaw.to_radians())
}

/// `angle_deg` in (-180°, 180°].
pub(crate) fn wrap_deg(angle_deg: f64) -> f64 {
    let wrapped = (angle_deg + 180.0).rem_euclid(360.0) - 180.0;
    if wrapped == -180.0 { 180.0 } else { wrapped }
}

/// The 4x4 homogeneous matrix, row-major (the `/ws` `emitter_from_receiver` field).
pub fn row_major(pose: &Isometry3<f64>) -> [f64; 16] {
    let matrix = pose.to_homogeneous();
    std::array::from_fn(|i| matrix[(i / 4, i % 4)])
}

/// A pose from translation (mm) and (roll, pitch, yaw) degrees.
pub fn pose_from_xyz_rpy(xyz_mm: [f64; 3], rpy_deg: [f64; 3]) -> Isometry3<f64> {
    Isometry3::from_parts(
        Vector3::from(xyz_mm).into(),
        rotation_from_rpy_deg(rpy_deg).into(),
    )
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;

    #[test]
    fn angles_round_trip_and_wrap() {
        let rpy = [180.0, 10.0, -35.0];
        let back = roll_pitch_yaw_deg(&rotation_from_rpy_deg(rpy));
        for (a, b) in rpy.iter().zip(back) {
            assert!((a - b).abs() < 1e-9, "{rpy:?} -> {back:?}");
        }
        assert_eq!(wrap_deg(-180.0), 180.0);
        assert_eq!(wrap_deg(190.0), -170.0);
        assert_eq!(wrap_deg(540.0), 180.0);
    }

    #[test]
    fn yaw_about_z_then_pitch_then_roll() {
        // Rz(90°): +x goes to +y.
        let r = rotation_from_rpy_deg([0.0, 0.0, 90.0]);
        assert!((r * Vector3::x() - Vector3::y()).norm() < 1e-12);
        let m = row_major(&pose_from_xyz_rpy([1.0, 2.0, 3.0], [0.0, 0.0, 90.0]));
        assert_eq!([m[3], m[7], m[11], m[15]], [1.0, 2.0, 3.0, 1.0]);
    }
}
