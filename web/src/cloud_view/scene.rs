//! The 3D view's reference lines, drawn with the cloud: the camera frame's axes at the origin, a floor
//! grid under the cloud, and the TOF board at the pose the bridge sends (the emitter triangle, the
//! receiver triangle and the receiver's axes). Camera frame, metres (x right, y down, z forward). The
//! emitter frame is drawn at the camera origin with its axes aligned (the board's mounting is not known to
//! the page). Plain maths, tested natively.

use cobotsense_core::ultrasonic::tof::Layout;
use nalgebra::{Matrix4, Point3};

/// One end of a line: position (m) and RGBA, packed like a cloud point (16 bytes).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LineVertex {
    pub position: [f32; 3],
    pub color: [u8; 4],
}

pub const RED: [u8; 4] = [230, 70, 60, 255];
pub const GREEN: [u8; 4] = [80, 200, 90, 255];
pub const BLUE: [u8; 4] = [80, 140, 255, 255];
const GRID: [u8; 4] = [70, 78, 90, 255];
const EMITTER: [u8; 4] = [240, 190, 60, 255];
const RECEIVER: [u8; 4] = [90, 220, 230, 255];
/// Axis length, m.
const AXIS_M: f32 = 0.1;
/// Receiver axes, m (the board is 48 mm across).
const RECEIVER_AXIS_M: f32 = 0.04;

fn line(out: &mut Vec<LineVertex>, a: [f32; 3], b: [f32; 3], color: [u8; 4]) {
    out.push(LineVertex { position: a, color });
    out.push(LineVertex { position: b, color });
}

/// x, y, z axes (red, green, blue) of a frame at `origin` with unit axis vectors `axes`.
fn axes(out: &mut Vec<LineVertex>, origin: [f32; 3], axes: [[f32; 3]; 3], length: f32) {
    for (axis, color) in axes.iter().zip([RED, GREEN, BLUE]) {
        let tip = [0, 1, 2].map(|i| origin[i] + axis[i] * length);
        line(out, origin, tip, color);
    }
}

/// The camera frame's axes at the origin.
pub fn camera_axes(out: &mut Vec<LineVertex>) {
    axes(
        out,
        [0.0; 3],
        [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        AXIS_M,
    );
}

/// Grid spacing for a span: about 10 cells, never below 1 mm.
pub fn grid_step(span: f32) -> f32 {
    cobotsense_core::chart::nice_step(f64::from(span).max(0.01), 10.0) as f32
}

/// A grid in the x-z plane at the bottom of the bounds (y down: the largest y), covering them.
pub fn floor_grid(out: &mut Vec<LineVertex>, lo: [f32; 3], hi: [f32; 3]) {
    let step = grid_step((hi[0] - lo[0]).max(hi[2] - lo[2]));
    let snap = |v: f32, up: bool| {
        if up {
            (v / step).ceil() * step
        } else {
            (v / step).floor() * step
        }
    };
    let (x0, x1) = (snap(lo[0].min(0.0), false), snap(hi[0].max(0.0), true));
    let (z0, z1) = (snap(lo[2].min(0.0), false), snap(hi[2], true));
    let y = hi[1];
    let cells = |a: f32, b: f32| ((b - a) / step).round().clamp(0.0, 200.0) as usize;
    for i in 0..=cells(x0, x1) {
        let x = x0 + i as f32 * step;
        line(out, [x, y, z0], [x, y, z1], GRID);
    }
    for i in 0..=cells(z0, z1) {
        let z = z0 + i as f32 * step;
        line(out, [x0, y, z], [x1, y, z], GRID);
    }
}

/// The TOF board: emitter triangle at the origin, receiver triangle and axes at `emitter_from_receiver`
/// (the `/ws` row-major 4x4, mm).
pub fn tof_board(out: &mut Vec<LineVertex>, layout: &Layout, emitter_from_receiver: &[f64; 16]) {
    let pose = Matrix4::from_row_slice(emitter_from_receiver);
    let metres = |p: Point3<f64>| [p.x, p.y, p.z].map(|v| (v / 1000.0) as f32);
    let in_emitter = |p: &Point3<f64>| metres(pose.transform_point(p));
    let triangle = |out: &mut Vec<LineVertex>, corners: [[f32; 3]; 3], color| {
        for i in 0..3 {
            line(out, corners[i], corners[(i + 1) % 3], color);
        }
    };
    triangle(out, layout.emitters.map(metres), EMITTER);
    triangle(out, layout.receivers.map(|r| in_emitter(&r)), RECEIVER);
    let origin = in_emitter(&Point3::origin());
    let rotation = pose.fixed_view::<3, 3>(0, 0);
    let unit = |column: usize| [0, 1, 2].map(|row| rotation[(row, column)] as f32);
    axes(out, origin, [unit(0), unit(1), unit(2)], RECEIVER_AXIS_M);
}

#[cfg(test)]
mod tests {
    use super::*;
    use cobotsense_core::ultrasonic::tof::{TofGeometry, pose};

    #[test]
    fn the_board_is_drawn_where_the_pose_puts_it() {
        let layout = TofGeometry::default().layout().unwrap();
        // Receiver 400 mm ahead, facing the emitter (roll 180°).
        let pose = pose::pose_from_xyz_rpy([10.0, -20.0, 400.0], [180.0, 0.0, 0.0]);
        let mut lines = Vec::new();
        tof_board(&mut lines, &layout, &pose::row_major(&pose));
        // 3 + 3 triangle edges and 3 axes, two ends each.
        assert_eq!(lines.len(), 18);
        // The emitter triangle lies in z = 0 with its corners 27.7 mm from the centre.
        for v in &lines[..6] {
            assert!(v.position[2].abs() < 1e-9);
            let r = v.position[0].hypot(v.position[1]);
            assert!((r - 0.048 / 3f32.sqrt()).abs() < 1e-6, "{r}");
        }
        // The receiver triangle is 0.4 m ahead, around (0.01, -0.02).
        for v in &lines[6..12] {
            assert!((v.position[2] - 0.4).abs() < 1e-6);
            assert!(((v.position[0] - 0.01).hypot(v.position[1] + 0.02) - 0.0277).abs() < 1e-3);
        }
        // The receiver's z axis points back at the emitter (roll 180°).
        let (z_from, z_to) = (lines[16].position, lines[17].position);
        assert_eq!(lines[16].color, BLUE);
        assert!((z_to[2] - z_from[2] + RECEIVER_AXIS_M).abs() < 1e-6);
    }

    #[test]
    fn the_grid_covers_the_cloud_on_its_floor() {
        assert_eq!(grid_step(1.0), 0.1);
        assert_eq!(grid_step(3.0), 0.5);
        let mut lines = Vec::new();
        floor_grid(&mut lines, [-0.3, -0.2, 0.5], [0.3, 0.25, 1.0]);
        assert!(lines.iter().all(|v| v.position[1] == 0.25));
        let xs: Vec<f32> = lines.iter().map(|v| v.position[0]).collect();
        let zs: Vec<f32> = lines.iter().map(|v| v.position[2]).collect();
        let min = |v: &[f32]| v.iter().copied().fold(f32::MAX, f32::min);
        let max = |v: &[f32]| v.iter().copied().fold(f32::MIN, f32::max);
        assert!(min(&xs) <= -0.3 + 1e-6 && max(&xs) >= 0.3 - 1e-6);
        // From the camera (z = 0) to beyond the cloud.
        assert!(min(&zs).abs() < 1e-6 && max(&zs) >= 1.0 - 1e-6);
        let mut axes = Vec::new();
        camera_axes(&mut axes);
        assert_eq!(axes.len(), 6);
        assert_eq!(axes[5].position, [0.0, 0.0, AXIS_M]);
    }
}
