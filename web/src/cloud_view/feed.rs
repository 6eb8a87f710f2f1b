//! The hand-over from the camera's frame loop to the 3D view: the newest pseudo-depth cloud (seed 004),
//! built on the page's thread from the frame the tracker just used, and when it was captured; during a
//! seed 004 Table 1 run, the newest frame itself (the view builds its clouds at the run's rates).

use cobotsense_core::cloud::PointCloud;

/// Default stride of the live pseudo-depth cloud: every 4th pixel (19 k points at 640x480), light enough
/// for a software GPU; 1 gives every pixel.
pub const DEFAULT_STRIDE: usize = 4;

#[derive(Debug)]
pub struct CloudFeed {
    /// The view wants clouds (its renderer is up and the user switched the live cloud on).
    pub wanted: bool,
    pub stride: usize,
    pub cloud: PointCloud,
    /// A cloud the view has not drawn yet.
    pub fresh: bool,
    pub build_ms: f64,
    /// performance.now() of the frame's capture.
    pub captured_ms: f64,
    /// The view should frame this cloud afresh (a dropped depth image, not the next live frame).
    pub reframe: bool,
    /// The view wants the frames' pixels (a Table 1 run).
    pub keep_frame: bool,
    /// The newest frame's RGBA pixels and size, while `keep_frame` (empty until one arrives).
    pub frame_rgba: Vec<u8>,
    pub frame_size: (usize, usize),
}

impl Default for CloudFeed {
    fn default() -> Self {
        Self {
            wanted: false,
            stride: DEFAULT_STRIDE,
            cloud: PointCloud::default(),
            fresh: false,
            build_ms: 0.0,
            captured_ms: 0.0,
            reframe: false,
            keep_frame: false,
            frame_rgba: Vec::new(),
            frame_size: (0, 0),
        }
    }
}
