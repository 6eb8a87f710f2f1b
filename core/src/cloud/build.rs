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

    pub fn clear(&mut self) {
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

/// Fills a row of point colours from image row `v`.
type RowColors<'a> = &'a dyn Fn(usize, &mut [[u8; 3]]);

fn color_row(color: Option<RowColors>, v: usize, row: &mut Vec<[u8; 3]>, width: usize) {
    row.resize(width, [255, 255, 255]);
    if let Some(read) = color {
        read(v, row);
    }
}

/// `color` (the RGB frame, same size as the depth image) read row by row for the points' colours.
fn frame_rows(frame: &impl ColorFrame) -> impl Fn(usize, &mut [[u8; 3]]) + '_ {
    move |v, row| frame.map_row(v, 0, row, |r, g, b| [r, g, b])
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
    let read = color.map(|frame| move |v: usize, row: &mut [[u8; 3]]| frame.rgb_row(v, row));
    let read_ref = read.as_ref().map(|r| r as RowColors);
    back_project(intrinsics, stride, cloud, read_ref, |u, v| {
        let z = f64::from(depth.values[v * depth.width + u]) * scale;
        (z > 0.0 && z < intrinsics.depth_trunc_m).then_some(z)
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
    let mut gray_row = vec![0f64; frame.width()];
    let mut gray_at = usize::MAX;
    let mut gray = |u: usize, v: usize| {
        if gray_at != v {
            frame.map_row(v, 0, &mut gray_row, |r, g, b| f64::from(gray_of(r, g, b)) / 255.0);
            gray_at = v;
        }
        Some(gray_row[u])
    };
    let read = frame_rows(frame);
    back_project(&intrinsics, stride, cloud, Some(&read), &mut gray);
    Ok(intrinsics)
}

/// OpenCV's `COLOR_BGR2GRAY` / `RGB2GRAY` for 8 bits: (R·4899 + G·9617 + B·1868 + 2^13) >> 14.
pub fn gray_of(r: u8, g: u8, b: u8) -> u8 {
    ((u32::from(r) * 4899 + u32::from(g) * 9617 + u32::from(b) * 1868 + (1 << 13)) >> 14) as u8
}

fn back_project(
    intrinsics: &Intrinsics,
    stride: usize,
    cloud: &mut PointCloud,
    color: Option<RowColors>,
    mut depth_at: impl FnMut(usize, usize) -> Option<f64>,
) {
    cloud.clear();
    let (columns, rows) = rays(intrinsics, stride);
    cloud.positions.reserve(columns.len() * rows.len());
    cloud.colors.reserve(columns.len() * rows.len());
    let mut row_colors = Vec::new();
    for &(v, ray_y) in &rows {
        color_row(color, v, &mut row_colors, intrinsics.width);
        for (i, &ray_x) in columns.iter().enumerate() {
            let u = i * stride;
            if let Some(z) = depth_at(u, v) {
                cloud
                    .positions
                    .push([(ray_x * z) as f32, (ray_y * z) as f32, z as f32]);
                cloud.colors.push(row_colors[u]);
            }
        }
    }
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
        self.map_row(v, 0, row, |r, g, b| [r, g, b]);
    }
}
