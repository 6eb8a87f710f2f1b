//! What the 3D view keeps between animation frames: the renderer, the orbit camera and the mouse drag
//! moving it, the settings and the cloud last drawn, the reference lines, and whether the picture must
//! be drawn again. The mouse handlers and the view's loop both change it.

use cobotsense_core::ultrasonic::tof::Layout;

use super::feed::CloudFeed;
use super::orbit::{Orbit, OrbitDrag};
use super::renderer::{ColorBy, Renderer};
use super::scene_lines::{SceneInputs, SceneLines};
use crate::live::Rate;

/// The settings a picture is drawn with; a change redraws it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DrawSettings {
    pub point_size_px: f32,
    pub color_by: ColorBy,
}

pub struct ViewState {
    pub renderer: Renderer,
    pub orbit: Orbit,
    /// The camera has been framed on a cloud (the first one; a dropped one is framed afresh).
    framed: bool,
    /// Vertices packed for upload, reused from cloud to cloud.
    packed: Vec<u8>,
    /// Pictures drawn per second.
    pub rate: Rate,
    drag: Option<OrbitDrag>,
    /// Something changed since the last draw (a new cloud, the camera, the size, a setting): the view
    /// draws only then, so a software GPU is not kept busy redrawing the same picture.
    pub dirty: bool,
    pub last_settings: DrawSettings,
    /// The last cloud's bounds, m.
    pub cloud_bounds: Option<([f32; 3], [f32; 3])>,
    scene: SceneLines,
}

impl ViewState {
    /// A view on `renderer`, to be drawn on the first frame.
    pub fn new(renderer: Renderer) -> Self {
        Self {
            renderer,
            orbit: Orbit::default(),
            framed: false,
            packed: Vec::new(),
            rate: Rate::default(),
            drag: None,
            dirty: true,
            last_settings: DrawSettings {
                point_size_px: 0.0,
                color_by: ColorBy::Rgb,
            },
            cloud_bounds: None,
            scene: SceneLines::default(),
        }
    }

    /// Uploads the feed's cloud (not drawn yet), and frames the camera on it when it is the first cloud
    /// or the feed asks for it.
    pub fn show_cloud(&mut self, feed: &mut CloudFeed) {
        let drawn = self.renderer.upload(&feed.cloud, &mut self.packed);
        if drawn < feed.cloud.len() {
            web_sys::console::warn_1(
                &format!(
                    "cobotsense: the cloud has {} points, more than this GPU's textures hold: {drawn} drawn, an even sample",
                    feed.cloud.len()
                )
                .into(),
            );
        }
        self.dirty = true;
        if (feed.reframe || !self.framed)
            && let Some((lo, hi)) = feed.cloud.bounds()
        {
            self.orbit = Orbit::framing(lo, hi);
            self.framed = true;
            feed.reframe = false;
        }
        self.cloud_bounds = feed.cloud.bounds();
    }

    /// Rebuilds and uploads the reference lines when their inputs changed (see `SceneLines::refresh`);
    /// the number of line segments when it did.
    pub fn refresh_scene(
        &mut self,
        inputs: SceneInputs,
        layout: Option<&Layout>,
        now_ms: f64,
    ) -> Option<usize> {
        if !self.scene.refresh(inputs, layout, now_ms) {
            return None;
        }
        self.renderer
            .upload_lines(self.scene.vertices(), &mut self.packed);
        self.dirty = true;
        Some(self.scene.segments())
    }

    /// A mouse button went down at (`x`, `y`), client px: orbits, or pans with `pan` (shift).
    pub fn start_drag(&mut self, x: f64, y: f64, pan: bool) {
        self.drag = Some(OrbitDrag { x, y, pan });
    }

    /// The mouse moved to (`x`, `y`): moves the camera while dragging.
    pub fn drag_to(&mut self, x: f64, y: f64) {
        if let Some(drag) = &mut self.drag {
            drag.move_to(x, y, &mut self.orbit);
            self.dirty = true;
        }
    }

    pub fn end_drag(&mut self) {
        self.drag = None;
    }

    /// The wheel turned by `delta_y`: zooms.
    pub fn zoom(&mut self, delta_y: f64) {
        self.orbit.zoom(delta_y as f32);
        self.dirty = true;
    }
}
