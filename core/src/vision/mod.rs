//! Camera-side vision: frames and colour conversion exactly as OpenCV, and CAMShift person tracking on the
//! hue back-projection (seed 002), bit for bit with `cv2.CamShift` on the same pixels.
//!
//! The recipe is OpenCV's `camshift.py`: BGR -> HSV, mask `(0, smin, vmin)..(180, 255, vmax)`, a hue
//! histogram of the start window normalised to 0..255, the per-frame back-projection ANDed with the mask,
//! then CAMShift. [`Tracker`] wraps it with a track-quality figure; `docs/camshift.md` says which OpenCV
//! details are matched and how.

mod backproject;
mod cam_shift;
mod error;
pub mod exposure;
mod frame;
mod histogram;
mod hsv;
mod image;
mod mask;
mod mean_shift;
mod moments;
mod rect;
mod rotated_rect;
mod tracker;
pub mod y4m;
mod yuv;

pub use backproject::{HueLut, back_project, back_project_frame, back_project_region};
pub use cam_shift::{CamShift, cam_shift};
pub use error::VisionError;
pub use frame::{AnyFrame, ColorFrame, I420Frame, MAX_SIDE_PX, PackedFrame, PixelFormat};
pub use histogram::{HUE_RANGE, HueHistogram};
pub use hsv::{Hsv, hsv_from_rgb, to_hsv};
pub use image::{HsvImage, Plane};
pub use mask::HsvMask;
pub use mean_shift::{MeanShift, TermCriteria, mean_shift};
pub use moments::{CentralMoments, Moments};
pub use rect::Rect;
pub use rotated_rect::RotatedRect;
pub use tracker::{StageTimes, TrackQuality, TrackStep, Tracker, TrackerConfig};
pub use yuv::rgb_from_yuv;

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests;
