//! Owned images the pipeline writes into and reuses frame after frame: one 8-bit channel ([`Plane`]:
//! mask, back-projection) and HSV pixels ([`HsvImage`]).

use super::{Hsv, Rect};

/// One 8-bit channel, rows without padding.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Plane {
    width: usize,
    height: usize,
    data: Vec<u8>,
}

impl Plane {
    pub fn new(width: usize, height: usize) -> Self {
        Self {
            width,
            height,
            data: vec![0; width * height],
        }
    }

    pub(crate) fn width(&self) -> usize {
        self.width
    }

    pub(crate) fn height(&self) -> usize {
        self.height
    }

    pub fn data(&self) -> &[u8] {
        &self.data
    }

    pub(crate) fn data_mut(&mut self) -> &mut [u8] {
        &mut self.data
    }

    /// Changes the size, keeping the allocation when it is big enough (contents then unspecified).
    pub(crate) fn resize(&mut self, width: usize, height: usize) {
        self.width = width;
        self.height = height;
        self.data.resize(width * height, 0);
    }

    /// Row `y`, empty when outside.
    pub(crate) fn row(&self, y: usize) -> &[u8] {
        self.data
            .get(y * self.width..(y + 1) * self.width)
            .unwrap_or_default()
    }

    /// Rows of `rect`'s part inside the plane, each cut to its columns, with their y.
    pub(crate) fn rows_in(&self, rect: Rect) -> impl Iterator<Item = (usize, &[u8])> {
        let (xs, ys) = rect.intersect(Rect::frame(self.width, self.height)).ranges();
        ys.map(move |y| (y, self.row(y).get(xs.clone()).unwrap_or_default()))
    }

    /// Sum of the values inside `rect` (clipped to the plane): OpenCV's `prob[y:y+h, x:x+w].sum()`.
    pub(crate) fn sum_in(&self, rect: Rect) -> u64 {
        self.rows_in(rect)
            .map(|(_, row)| row.iter().map(|&p| u64::from(p)).sum::<u64>())
            .sum()
    }
}

/// HSV pixels in OpenCV's 8-bit convention, rows without padding.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct HsvImage {
    width: usize,
    height: usize,
    pixels: Vec<Hsv>,
}

impl HsvImage {
    pub(crate) fn width(&self) -> usize {
        self.width
    }

    pub(crate) fn height(&self) -> usize {
        self.height
    }

    pub(crate) fn pixels(&self) -> &[Hsv] {
        &self.pixels
    }

    pub(crate) fn pixels_mut(&mut self) -> &mut [Hsv] {
        &mut self.pixels
    }

    pub(crate) fn resize(&mut self, width: usize, height: usize) {
        self.width = width;
        self.height = height;
        self.pixels.resize(width * height, Hsv::default());
    }
}
