//! Reading a photo for the offline tools (`classify`, `detect`, `cloud`, `experiment lighting`): a PNG or
//! JPEG of any colour type, as RGB pixels for `core`.

use std::path::Path;

use anyhow::{Context, Result};
use cobotsense_core::vision::{PackedFrame, PixelFormat};

/// An image file's RGB pixels.
pub struct Photo {
    pub pixels: Vec<u8>,
    pub width: usize,
    pub height: usize,
}

impl Photo {
    /// The pixels as a frame for `core`.
    pub fn frame(&self) -> Result<PackedFrame<'_>> {
        Ok(PackedFrame::new(
            self.width,
            self.height,
            PixelFormat::Rgb,
            &self.pixels,
        )?)
    }
}

/// Reads a PNG or JPEG (any colour type) as RGB.
pub fn read_image(path: &Path) -> Result<Photo> {
    let image = image::open(path).with_context(|| format!("cannot read the image {}", path.display()))?;
    let rgb = image.to_rgb8();
    let (width, height) = (rgb.width() as usize, rgb.height() as usize);
    Ok(Photo {
        pixels: rgb.into_raw(),
        width,
        height,
    })
}
