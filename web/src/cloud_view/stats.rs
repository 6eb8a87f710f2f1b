//! The 3D view's numbers, as the panel's table and `window.cobotsense.state().cloud` report them: where
//! the cloud comes from, its size, the backend, and seed 004's Table 1 timings.

/// Where the view's cloud comes from.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum CloudSource {
    /// The live camera frames' gray level (seed 004).
    #[default]
    Pseudo,
    /// Depth files dropped on the view.
    Depth,
}

impl CloudSource {
    /// The test hook's word.
    pub fn name(self) -> &'static str {
        match self {
            CloudSource::Pseudo => "pseudo",
            CloudSource::Depth => "depth",
        }
    }

    /// The panel's words.
    pub fn describe(self) -> &'static str {
        match self {
            CloudSource::Pseudo => "live pseudo-depth",
            CloudSource::Depth => "depth image",
        }
    }
}

/// What the panel and `window.cobotsense.state().cloud` report.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CloudStats {
    pub source: CloudSource,
    pub points: usize,
    /// "webgpu" | "webgl" once the renderer is up.
    pub backend: Option<&'static str>,
    pub build_ms: f64,
    pub render_ms: f64,
    pub fps: f64,
    /// Frame captured -> its cloud drawn, ms.
    pub refresh_delay_ms: f64,
    pub problem: Option<String>,
    /// Reference line segments drawn (grid, axes, TOF board).
    pub scene_lines: usize,
    /// The TOF board is drawn at a pose from the bridge.
    pub tof_drawn: bool,
}
