//! `CloudBench`: the 3D view's renderer on its own, for `scripts/bench_cloud_view.sh` (tests/bench/cloud/),
//! which draws the same points with it (WebGPU and WebGL2) and with three.js in one headless Chromium. The
//! benchmark page loads the app's own wasm (`<body data-cobotsense-bench>`: the app is not mounted) and
//! drives every renderer from one `requestAnimationFrame` loop, so each is timed the same way.

use cobotsense_core::cloud::PointCloud;
use wasm_bindgen::prelude::*;
use web_sys::HtmlCanvasElement;

use super::orbit::Orbit;
use super::renderer::{ColorBy, Renderer};

#[wasm_bindgen]
pub struct CloudBench {
    renderer: Renderer,
    orbit: Orbit,
    aspect: f32,
}

#[wasm_bindgen]
impl CloudBench {
    /// The renderer on `canvas` with `backend` ("webgpu" or "webgl2") holding the points `positions`
    /// (x, y, z per point, m) coloured `colors` (r, g, b bytes per point), framed as the view frames a cloud.
    pub async fn create(
        canvas: HtmlCanvasElement,
        backend: String,
        positions: Vec<f32>,
        colors: Vec<u8>,
    ) -> Result<CloudBench, JsValue> {
        let backends = match backend.as_str() {
            "webgpu" => wgpu::Backends::BROWSER_WEBGPU,
            "webgl2" => wgpu::Backends::GL,
            other => return Err(format!("backend {other:?}: expected \"webgpu\" or \"webgl2\"").into()),
        };
        if positions.len() != colors.len() || !positions.len().is_multiple_of(3) {
            return Err(format!(
                "{} position and {} colour values: expected three of each per point",
                positions.len(),
                colors.len()
            )
            .into());
        }
        let aspect = canvas.width().max(1) as f32 / canvas.height().max(1) as f32;
        let mut renderer = Renderer::with_backends(canvas, backends).await?;
        let cloud = PointCloud {
            positions: positions.chunks_exact(3).map(|p| [p[0], p[1], p[2]]).collect(),
            colors: colors.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect(),
        };
        let (lo, hi) = cloud.bounds().ok_or("no points")?;
        let drawn = renderer.upload(&cloud, &mut Vec::new());
        if drawn < cloud.len() {
            return Err(format!("{} points, of which this GPU draws {drawn}", cloud.len()).into());
        }
        Ok(Self {
            renderer,
            orbit: Orbit::framing(lo, hi),
            aspect,
        })
    }

    /// "webgpu" or "webgl".
    pub fn backend(&self) -> String {
        self.renderer.backend.to_owned()
    }

    /// Clip-from-world (column-major, depth 0..1) with the camera turned `yaw` rad from the framing view:
    /// the matrix [`CloudBench::draw`] draws with, for the other renderers to draw the same picture.
    pub fn view_proj(&self, yaw: f32) -> Vec<f32> {
        self.matrix(yaw).to_vec()
    }

    /// Draws one frame: the camera turned `yaw` rad, points `point_size_px` pixels wide, RGB colours.
    pub fn draw(&mut self, yaw: f32, point_size_px: f32) -> Result<(), JsValue> {
        let view_proj = self.matrix(yaw);
        Ok(self.renderer.render(&view_proj, point_size_px, ColorBy::Rgb)?)
    }
}

impl CloudBench {
    fn matrix(&self, yaw: f32) -> [f32; 16] {
        let mut orbit = self.orbit;
        orbit.yaw += yaw;
        orbit.view_proj(self.aspect)
    }
}
