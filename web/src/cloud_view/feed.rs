//! The hand-over from the camera's frame loop to the 3D view: the newest pseudo-depth cloud (seed 004),
//! built on the page's thread from the frame the tracker just used, and when it was captured.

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
        }
    }
}
