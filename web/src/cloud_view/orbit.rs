//! The 3D view's camera: orbits a target point (drag), pans (shift-drag), zooms (wheel). Looks at the
//! cloud in its camera frame (x right, y down, z forward), starting from behind the sensor. Produces the
//! view-projection matrix with wgpu's 0..1 clip depth; `OrbitDrag` turns a mouse drag into its moves.
//! Plain maths, tested natively.

use nalgebra::{Isometry3, Matrix4, Perspective3, Point3, Vector3};

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Orbit {
    pub target: [f32; 3],
    /// Around the camera frame's -y (up) axis, radians; 0 = looking along +z.
    pub yaw: f32,
    /// Up/down, radians, within ±85°.
    pub pitch: f32,
    pub distance: f32,
    pub fov_y: f32,
}

impl Default for Orbit {
    fn default() -> Self {
        Self {
            target: [0.0, 0.0, 1.0],
            yaw: 0.0,
            pitch: 0.0,
            distance: 1.5,
            fov_y: 50f32.to_radians(),
        }
    }
}

impl Orbit {
    /// Frames a cloud with these bounds (centre, far enough to see it all).
    pub fn framing(lo: [f32; 3], hi: [f32; 3]) -> Self {
        let centre = [0, 1, 2].map(|a| 0.5 * (lo[a] + hi[a]));
        let radius = (0..3)
            .map(|a| (hi[a] - lo[a]).powi(2))
            .sum::<f32>()
            .sqrt()
            .max(0.05)
            * 0.5;
        let fov_y = 50f32.to_radians();
        Self {
            target: centre,
            distance: radius / (0.5 * fov_y).tan() * 1.1,
            fov_y,
            ..Self::default()
        }
    }

    pub fn eye(&self) -> [f32; 3] {
        let (yaw, pitch) = (self.yaw, self.pitch);
        // Behind the target along -z, rotated; "up" is -y in the camera frame.
        let offset = [
            -self.distance * pitch.cos() * yaw.sin(),
            -self.distance * pitch.sin(),
            -self.distance * pitch.cos() * yaw.cos(),
        ];
        [0, 1, 2].map(|a| self.target[a] + offset[a])
    }

    pub fn rotate(&mut self, dx_px: f32, dy_px: f32) {
        self.yaw += dx_px * 0.01;
        self.pitch = (self.pitch + dy_px * 0.01).clamp(-85f32.to_radians(), 85f32.to_radians());
    }

    pub fn zoom(&mut self, wheel: f32) {
        self.distance = (self.distance * (1.0 + wheel * 0.001)).clamp(0.05, 100.0);
    }

    /// Moves the target in the view plane by a drag of (dx, dy) px on a view `height_px` tall.
    pub fn pan(&mut self, dx_px: f32, dy_px: f32, height_px: f32) {
        let scale = 2.0 * self.distance * (0.5 * self.fov_y).tan() / height_px.max(1.0);
        let (right, up) = self.axes();
        for a in 0..3 {
            self.target[a] += (-dx_px * right[a] + dy_px * up[a]) * scale;
        }
    }

    fn axes(&self) -> ([f32; 3], [f32; 3]) {
        let eye = Vector3::from(self.eye());
        let forward = (Vector3::from(self.target) - eye).normalize();
        let up = Vector3::new(0.0, -1.0, 0.0);
        let right = forward.cross(&up).normalize();
        let true_up = right.cross(&forward);
        (right.into(), true_up.into())
    }

    /// Clip-from-world, column-major, depth 0..1 (WebGPU's convention, also used on WebGL by wgpu).
    pub fn view_proj(&self, aspect: f32) -> [f32; 16] {
        let view = Isometry3::look_at_rh(
            &Point3::from(self.eye()),
            &Point3::from(self.target),
            &Vector3::new(0.0, -1.0, 0.0),
        );
        let near = (self.distance * 0.01).max(0.001);
        let projection = Perspective3::new(aspect.max(1e-3), self.fov_y, near, self.distance * 20.0 + 10.0);
        // OpenGL's -1..1 depth to 0..1.
        let depth_fix = Matrix4::new(
            1.0, 0.0, 0.0, 0.0, //
            0.0, 1.0, 0.0, 0.0, //
            0.0, 0.0, 0.5, 0.5, //
            0.0, 0.0, 0.0, 1.0,
        );
        let m = depth_fix * projection.as_matrix() * view.to_homogeneous();
        let mut out = [0.0; 16];
        out.copy_from_slice(m.as_slice());
        out
    }
}

/// Pans are scaled as on a view this tall, px (the panel's canvas, near enough for a mouse drag).
const PAN_VIEW_HEIGHT_PX: f32 = 400.0;

/// A mouse drag on the view: where the pointer was last (client px) and whether it pans (shift held
/// when it started) or orbits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrbitDrag {
    pub x: f64,
    pub y: f64,
    pub pan: bool,
}

impl OrbitDrag {
    /// Moves `orbit` by the pointer's motion to (`x`, `y`) and follows the pointer there.
    pub fn move_to(&mut self, x: f64, y: f64, orbit: &mut Orbit) {
        let (dx, dy) = ((x - self.x) as f32, (y - self.y) as f32);
        if self.pan {
            orbit.pan(dx, dy, PAN_VIEW_HEIGHT_PX);
        } else {
            orbit.rotate(dx, dy);
        }
        (self.x, self.y) = (x, y);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn project(m: &[f32; 16], p: [f32; 3]) -> [f32; 3] {
        let m = Matrix4::from_column_slice(m);
        let v = m * nalgebra::Vector4::new(p[0], p[1], p[2], 1.0);
        [v.x / v.w, v.y / v.w, v.z / v.w]
    }

    #[test]
    fn the_target_is_centred_and_camera_y_down_is_screen_down() {
        let orbit = Orbit::framing([-1.0, -1.0, 1.0], [1.0, 1.0, 3.0]);
        let m = orbit.view_proj(4.0 / 3.0);
        let centre = project(&m, orbit.target);
        assert!(centre[0].abs() < 1e-5 && centre[1].abs() < 1e-5);
        assert!((0.0..1.0).contains(&centre[2]), "depth in 0..1: {}", centre[2]);
        // A point lower in the camera frame (+y) is lower on screen (-y in clip space).
        let below = project(&m, [0.0, 0.5, 2.0]);
        assert!(below[1] < 0.0);
        // +x (right in the camera image) is right on screen.
        assert!(project(&m, [0.5, 0.0, 2.0])[0] > 0.0);
        // Every corner of the bounds is in view.
        for corner in [[-1.0, -1.0, 1.0], [1.0, 1.0, 3.0], [1.0, -1.0, 3.0]] {
            let p = project(&m, corner);
            assert!(p[0].abs() <= 1.0 && p[1].abs() <= 1.0, "{corner:?} -> {p:?}");
        }
    }

    #[test]
    fn a_drag_orbits_or_pans_by_the_pointers_motion() {
        let start = Orbit::default();
        let mut orbiting = start;
        let mut drag = OrbitDrag {
            x: 10.0,
            y: 20.0,
            pan: false,
        };
        drag.move_to(30.0, 25.0, &mut orbiting);
        drag.move_to(40.0, 25.0, &mut orbiting);
        let mut rotated = start;
        rotated.rotate(30.0, 5.0);
        assert!((orbiting.yaw - rotated.yaw).abs() < 1e-6 && (orbiting.pitch - rotated.pitch).abs() < 1e-6);
        assert_eq!(orbiting.target, start.target);
        assert_eq!((drag.x, drag.y), (40.0, 25.0));
        let mut panning = start;
        let mut drag = OrbitDrag {
            x: 0.0,
            y: 0.0,
            pan: true,
        };
        drag.move_to(-8.0, 6.0, &mut panning);
        let mut panned = start;
        panned.pan(-8.0, 6.0, PAN_VIEW_HEIGHT_PX);
        assert_eq!(panning, panned);
        assert_ne!(panning.target, start.target);
    }
}
