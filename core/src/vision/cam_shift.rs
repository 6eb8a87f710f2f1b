//! CAMShift, `cv::CamShift`: mean shift, then the window padded by 10 px each side, its second moments
//! turned into the object's orientation and axis lengths (a rotated rect), and the next search window
//! from that rect's extent, clipped to the image. Operation for operation as OpenCV 4.x, so the same
//! back-projection gives the same numbers.

use std::f64::consts::PI;

use super::mean_shift::{mean_shift_reading, round_px};
use super::{Moments, Plane, Rect, RotatedRect, TermCriteria, VisionError};

/// OpenCV's `TOLERANCE`: the mean-shift window grows by this on each side before the moments are taken.
const PAD_PX: i32 = 10;

/// One CAMShift call's answer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CamShift {
    /// The object's box and the window to search in next frame.
    Found {
        rect: RotatedRect,
        window: Rect,
        /// Mean-shift steps (see [`super::MeanShift::iterations`]).
        iterations: u32,
    },
    /// No mass under the padded window (OpenCV returns an all-zero rect). `window` is that padded
    /// window, which OpenCV also hands back.
    Lost { window: Rect },
}

impl CamShift {
    /// Where to search next frame.
    pub fn window(&self) -> Rect {
        match *self {
            CamShift::Found { window, .. } | CamShift::Lost { window } => window,
        }
    }

    pub fn rect(&self) -> Option<RotatedRect> {
        match *self {
            CamShift::Found { rect, .. } => Some(rect),
            CamShift::Lost { .. } => None,
        }
    }
}

/// `cv::CamShift(prob, window, criteria)`.
pub fn cam_shift(prob: &Plane, window: Rect, criteria: TermCriteria) -> Result<CamShift, VisionError> {
    cam_shift_reading(prob, window, criteria).map(|(shift, _)| shift)
}

/// [`cam_shift`], and the smallest rect holding every pixel of `prob` it read: its answer depends on
/// nothing outside that rect.
pub(crate) fn cam_shift_reading(
    prob: &Plane,
    window: Rect,
    criteria: TermCriteria,
) -> Result<(CamShift, Rect), VisionError> {
    let mut read = Rect::default();
    let shifted = mean_shift_reading(prob, window, criteria, &mut read)?;
    let frame = Rect::frame(prob.width(), prob.height());
    let padded = pad(shifted.window, frame);
    let read = read.union(padded);
    let m = Moments::of(prob, padded);
    if m.m00.abs() < f64::EPSILON {
        return Ok((CamShift::Lost { window: padded }, read));
    }
    let inv_m00 = 1.0 / m.m00;
    let xc = round_px(m.m10 * inv_m00 + f64::from(padded.x));
    let yc = round_px(m.m01 * inv_m00 + f64::from(padded.y));
    let axes = Axes::of(&m, inv_m00);
    let (cs, sn) = (axes.cos, axes.sin);

    let side = |a: f64, b: f64| round_px((axes.length * a).abs()).max(round_px((axes.width * b).abs())) + 2;
    let mut next = Rect::new(0, 0, side(cs, sn).min((frame.width - xc) * 2), 0);
    next.height = side(sn, cs).min((frame.height - yc) * 2);
    next.x = (xc - next.width / 2).max(0);
    next.y = (yc - next.height / 2).max(0);
    next.width = next.width.min(frame.width - next.x);
    next.height = next.height.min(frame.height - next.y);

    let rect = RotatedRect {
        center_x: next.x as f32 + next.width as f32 * 0.5,
        center_y: next.y as f32 + next.height as f32 * 0.5,
        width: axes.width as f32,
        height: axes.length as f32,
        angle_deg: angle_deg(axes.theta),
    };
    let found = CamShift::Found {
        rect,
        window: next,
        iterations: shifted.iterations,
    };
    Ok((found, read))
}

/// The window grown by [`PAD_PX`] on each side, cut at the image (OpenCV's order of operations).
fn pad(window: Rect, frame: Rect) -> Rect {
    let mut padded = window;
    padded.x = (padded.x - PAD_PX).max(0);
    padded.y = (padded.y - PAD_PX).max(0);
    padded.width += 2 * PAD_PX;
    if padded.x + padded.width > frame.width {
        padded.width = frame.width - padded.x;
    }
    padded.height += 2 * PAD_PX;
    if padded.y + padded.height > frame.height {
        padded.height = frame.height - padded.y;
    }
    padded
}

/// Orientation and axis lengths (4 standard deviations) of the mass, the long axis first.
struct Axes {
    theta: f64,
    cos: f64,
    sin: f64,
    length: f64,
    width: f64,
}

impl Axes {
    fn of(m: &Moments, inv_m00: f64) -> Self {
        let mu = m.central();
        let (a, b, c) = (mu.mu20 * inv_m00, mu.mu11 * inv_m00, mu.mu02 * inv_m00);
        let square = (4.0 * b * b + (a - c) * (a - c)).sqrt();
        let mut theta = (2.0 * b).atan2(a - c + square);
        let (mut cs, mut sn) = (theta.cos(), theta.sin());
        // Numeric error can take these a hair below zero: OpenCV clamps them.
        let rotate_a = (cs * cs * mu.mu20 + 2.0 * cs * sn * mu.mu11 + sn * sn * mu.mu02).max(0.0);
        let rotate_c = (sn * sn * mu.mu20 - 2.0 * cs * sn * mu.mu11 + cs * cs * mu.mu02).max(0.0);
        let mut length = (rotate_a * inv_m00).sqrt() * 4.0;
        let mut width = (rotate_c * inv_m00).sqrt() * 4.0;
        if length < width {
            std::mem::swap(&mut length, &mut width);
            std::mem::swap(&mut cs, &mut sn);
            theta = PI * 0.5 - theta;
        }
        Self {
            theta,
            cos: cs,
            sin: sn,
            length,
            width,
        }
    }
}

/// OpenCV's box angle: `(π/2 + θ)` in degrees as float, wrapped into 0..180.
fn angle_deg(theta: f64) -> f32 {
    let mut angle = ((PI * 0.5 + theta) * 180.0 / PI) as f32;
    while angle < 0.0 {
        angle += 360.0;
    }
    while angle >= 360.0 {
        angle -= 360.0;
    }
    if angle >= 180.0 {
        angle -= 180.0;
    }
    angle
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests;
