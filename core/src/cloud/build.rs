//! The pinhole back-projection itself, for real and pseudo depth.

use super::{CloudError, Intrinsics};
use crate::vision::ColorFrame;

/// A depth image: raw values, row-major, 0 = invalid.
#[derive(Debug, Clone, Copy)]
pub struct DepthImage<'a> {
    pub width: usize,
    pub height: usize,
    pub values: &'a [u16],
}

/// Points in the camera frame (metres) with one RGB colour each, in pixel order.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PointCloud {
    pub positions: Vec<[f32; 3]>,
    pub colors: Vec<[u8; 3]>,
}

impl PointCloud {
    pub fn len(&self) -> usize {
        self.positions.len()
    }

    pub fn is_empty(&self) -> bool {
        self.positions.is_empty()
    }

    pub(crate) fn clear(&mut self) {
        self.positions.clear();
        self.colors.clear();
    }

    /// (min, max) corners, `None` when empty.
    pub fn bounds(&self) -> Option<([f32; 3], [f32; 3])> {
        let first = *self.positions.first()?;
        Some(self.positions.iter().fold((first, first), |(lo, hi), p| {
            (
                [lo[0].min(p[0]), lo[1].min(p[1]), lo[2].min(p[2])],
                [hi[0].max(p[0]), hi[1].max(p[1]), hi[2].max(p[2])],
            )
        }))
    }
}

/// Precomputed (u - cx) / fx per column and (v - cy) / fy per row.
fn rays(intrinsics: &Intrinsics, stride: usize) -> (Vec<f64>, Vec<(usize, f64)>) {
    let columns = (0..intrinsics.width)
        .step_by(stride)
        .map(|u| (u as f64 - intrinsics.cx) / intrinsics.fx);
    let rows = (0..intrinsics.height)
        .step_by(stride)
        .map(|v| (v, (v as f64 - intrinsics.cy) / intrinsics.fy));
    (columns.collect(), rows.collect())
}

/// Points of a real depth image (Open3D's `create_from_depth_image`: z = value / depth_scale, kept when
/// 0 < z < depth_trunc), every `stride`-th pixel in both directions, coloured from `color` when given
/// (white otherwise), into `cloud` (cleared first).
pub fn from_depth(
    depth: &DepthImage,
    intrinsics: &Intrinsics,
    color: Option<&dyn ColorFrameDyn>,
    stride: usize,
    cloud: &mut PointCloud,
) -> Result<(), CloudError> {
    check(depth.width, depth.height, intrinsics, stride)?;
    if depth.values.len() != depth.width * depth.height {
        return Err(CloudError::Length {
            what: "depth image",
            width: depth.width,
            height: depth.height,
            expected: depth.width * depth.height,
            got: depth.values.len(),
        });
    }
    if let Some(frame) = color {
        check_color(frame.size(), intrinsics)?;
    }
    let scale = 1.0 / intrinsics.depth_scale;
    let is_point = |raw: u16| {
        let z = f64::from(raw) * scale;
        z > 0.0 && z < intrinsics.depth_trunc_m
    };
    // `is_point` holds exactly for 1..=last_point (z grows with the raw value): one integer
    // comparison per pixel instead of two float ones.
    let last_point = last_raw_where(is_point);
    back_project(intrinsics, stride, cloud, color, |u, v, _| {
        let raw = depth.values[v * depth.width + u];
        (f64::from(raw) * scale, raw.wrapping_sub(1) < last_point)
    });
    Ok(())
}

/// Seed 004's pseudo-depth: z = gray / 255 (OpenCV's BGR2GRAY of the frame), fx = fy = 500, centre
/// (w // 2, h // 2); every pixel is a point, coloured by the frame. Not a distance: a picture of
/// brightness in 3D, as the seed describes it.
pub fn pseudo_depth(
    frame: &impl ColorFrame,
    stride: usize,
    cloud: &mut PointCloud,
) -> Result<Intrinsics, CloudError> {
    let intrinsics = Intrinsics::seed_004(frame.width(), frame.height());
    check(frame.width(), frame.height(), &intrinsics, stride)?;
    // The depth is the gray level of the colour the point gets: the frame is read once per row.
    back_project(&intrinsics, stride, cloud, Some(frame), |_, _, [r, g, b]| {
        (f64::from(gray_of(r, g, b)) / 255.0, true)
    });
    Ok(intrinsics)
}

/// The number of raw depth values `1..=n` that are points, for a predicate that holds on a (possibly empty)
/// run starting at 1 (z = raw / scale is positive and grows with raw; the truncation cuts the run).
fn last_raw_where(is_point: impl Fn(u16) -> bool) -> u16 {
    // Binary search for the first raw value past the run.
    let (mut lo, mut hi) = (1u32, u32::from(u16::MAX) + 1);
    while lo < hi {
        let mid = (lo + hi) / 2;
        if is_point(mid as u16) {
            lo = mid + 1;
        } else {
            hi = mid;
        }
    }
    (lo - 1) as u16
}

/// OpenCV's `COLOR_BGR2GRAY` / `RGB2GRAY` for 8 bits: (R·4899 + G·9617 + B·1868 + 2^13) >> 14.
pub fn gray_of(r: u8, g: u8, b: u8) -> u8 {
    ((u32::from(r) * 4899 + u32::from(g) * 9617 + u32::from(b) * 1868 + (1 << 13)) >> 14) as u8
}

/// The pinhole loop. `depth_at(u, v, rgb)` gives the pixel's z in metres and whether it is a point.
///
/// Every pixel is written at the next free slot of buffers sized for the whole image, and the slot is
/// kept only when the pixel is a point (`count += valid`): no branch and no `push` per point, which is
/// what holds a 640x480 frame near a millisecond. The buffers are resized only when a bigger image
/// comes (they keep their length between calls, so nothing is zeroed again per frame).
fn back_project(
    intrinsics: &Intrinsics,
    stride: usize,
    cloud: &mut PointCloud,
    color: Option<&dyn ColorFrameDyn>,
    depth_at: impl Fn(usize, usize, [u8; 3]) -> (f64, bool),
) {
    let (columns, rows) = rays(intrinsics, stride);
    let slots = columns.len() * rows.len();
    cloud.positions.resize(slots, [0.0; 3]);
    cloud.colors.resize(slots, [0; 3]);
    // White where there is no colour image.
    let mut row_colors = vec![[255u8; 3]; intrinsics.width];
    let mut count = 0;
    for &(v, ray_y) in &rows {
        if let Some(frame) = color {
            frame.rgb_row(v, &mut row_colors);
        }
        let positions = &mut cloud.positions[count..count + columns.len()];
        let colors = &mut cloud.colors[count..count + columns.len()];
        let mut in_row = 0;
        for (i, &ray_x) in columns.iter().enumerate() {
            let u = i * stride;
            let rgb = row_colors[u];
            let (z, valid) = depth_at(u, v, rgb);
            // `in_row <= i < columns.len()`: the slot always exists.
            positions[in_row] = [(ray_x * z) as f32, (ray_y * z) as f32, z as f32];
            colors[in_row] = rgb;
            in_row += usize::from(valid);
        }
        count += in_row;
    }
    cloud.positions.truncate(count);
    cloud.colors.truncate(count);
}

fn check(width: usize, height: usize, intrinsics: &Intrinsics, stride: usize) -> Result<(), CloudError> {
    if stride == 0 {
        return Err(CloudError::Stride);
    }
    if (width, height) != (intrinsics.width, intrinsics.height) {
        return Err(CloudError::Size {
            width: intrinsics.width,
            height: intrinsics.height,
            got_width: width,
            got_height: height,
        });
    }
    Ok(())
}

fn check_color(size: (usize, usize), intrinsics: &Intrinsics) -> Result<(), CloudError> {
    check(size.0, size.1, intrinsics, 1)
}

/// A colour frame behind a reference, so `from_depth` can take any frame type or none.
pub trait ColorFrameDyn {
    fn size(&self) -> (usize, usize);
    fn rgb_row(&self, v: usize, row: &mut [[u8; 3]]);
}

impl<F: ColorFrame> ColorFrameDyn for F {
    fn size(&self) -> (usize, usize) {
        (self.width(), self.height())
    }

    fn rgb_row(&self, v: usize, row: &mut [[u8; 3]]) {
        ColorFrame::rgb_row(self, v, 0, row);
    }
}
