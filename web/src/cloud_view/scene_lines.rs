//! The reference lines the 3D view draws (grid, axes, the TOF board), kept between frames and rebuilt
//! only when what they show changed: a moving TOF board at most every `POSE_REDRAW_MS`, so a software GPU
//! is not kept redrawing at the TOF board's 60 Hz. Plain state, tested natively.

use cobotsense_core::ultrasonic::tof::Layout;

use super::scene::{self, LineVertex};

/// Bounds the grid covers before there is a cloud, m (room for the TOF board ahead of the camera).
pub const EMPTY_BOUNDS: ([f32; 3], [f32; 3]) = ([-0.5, -0.3, 0.0], [0.5, 0.3, 1.0]);
/// A moving TOF board redraws the view at most this often, ms (a software GPU must keep up with video).
pub const POSE_REDRAW_MS: f64 = 100.0;

/// What the reference lines are built from; they are rebuilt when it changes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SceneInputs {
    /// The cloud's bounds (`EMPTY_BOUNDS` before there is one), m: the floor grid covers them.
    pub bounds: ([f32; 3], [f32; 3]),
    /// The TOF board's pose from the bridge (`emitter_from_receiver`: row-major 4x4, mm), if one came.
    pub pose: Option<[f64; 16]>,
    /// The grid and the camera axes are shown.
    pub grid: bool,
    /// The TOF board is shown (when there is a pose).
    pub board: bool,
}

/// The inputs the lines were last built from, and when.
#[derive(Debug, Clone, Copy, PartialEq)]
struct BuiltFrom {
    inputs: SceneInputs,
    at_ms: f64,
}

/// The reference lines as pairs of vertices, and what they were built from.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SceneLines {
    built_from: Option<BuiltFrom>,
    vertices: Vec<LineVertex>,
}

impl SceneLines {
    /// Rebuilds the lines when `inputs` differ from the last ones (when only the pose moved, not before
    /// `POSE_REDRAW_MS` since the last build); true when it did. `layout`: the TOF board's, without
    /// which the board is not drawn.
    pub fn refresh(&mut self, inputs: SceneInputs, layout: Option<&Layout>, now_ms: f64) -> bool {
        if let Some(last) = self.built_from {
            let only_pose = SceneInputs {
                pose: inputs.pose,
                ..last.inputs
            } == inputs;
            if last.inputs == inputs || (only_pose && now_ms - last.at_ms < POSE_REDRAW_MS) {
                return false;
            }
        }
        self.vertices.clear();
        if inputs.grid {
            scene::camera_axes(&mut self.vertices);
            scene::floor_grid(&mut self.vertices, inputs.bounds.0, inputs.bounds.1);
        }
        if let (true, Some(pose), Some(layout)) = (inputs.board, inputs.pose, layout) {
            scene::tof_board(&mut self.vertices, layout, &pose);
        }
        self.built_from = Some(BuiltFrom {
            inputs,
            at_ms: now_ms,
        });
        true
    }

    /// The lines' ends, two vertices per line.
    pub fn vertices(&self) -> &[LineVertex] {
        &self.vertices
    }

    /// Line segments.
    pub fn segments(&self) -> usize {
        self.vertices.len() / 2
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use cobotsense_core::ultrasonic::tof::{TofGeometry, pose};

    #[test]
    fn the_lines_are_rebuilt_when_their_inputs_change_and_a_moving_board_at_most_every_100_ms() {
        let layout = TofGeometry::default().layout().unwrap();
        let at = |z_mm: f64| pose::row_major(&pose::pose_from_xyz_rpy([0.0, 0.0, z_mm], [180.0, 0.0, 0.0]));
        let mut inputs = SceneInputs {
            bounds: EMPTY_BOUNDS,
            pose: None,
            grid: true,
            board: true,
        };
        let mut lines = SceneLines::default();
        assert!(lines.refresh(inputs, Some(&layout), 0.0));
        let grid_only = lines.segments();
        assert!(grid_only > 3, "{grid_only}");
        assert!(!lines.refresh(inputs, Some(&layout), 5000.0), "nothing changed");
        // A pose arrives: the first one is drawn at once (the last build was long ago).
        inputs.pose = Some(at(400.0));
        assert!(lines.refresh(inputs, Some(&layout), 5000.0));
        assert_eq!(lines.segments(), grid_only + 9);
        // The board moves: not again within 100 ms, then yes.
        inputs.pose = Some(at(410.0));
        assert!(!lines.refresh(inputs, Some(&layout), 5099.0));
        assert!(lines.refresh(inputs, Some(&layout), 5100.0));
        // Another setting changes at once, whenever.
        inputs.grid = false;
        assert!(lines.refresh(inputs, Some(&layout), 5101.0));
        assert_eq!(lines.segments(), 9);
        assert_eq!(lines.vertices().len(), 18);
        // Without the board's layout, no board.
        inputs.board = false;
        assert!(lines.refresh(inputs, None, 5102.0));
        inputs.board = true;
        assert!(lines.refresh(inputs, None, 5103.0));
        assert_eq!(lines.segments(), 0);
    }
}
