//! 16-bit depth PNGs (the RGB-D datasets' format: one 16-bit channel of depth units, 0 = no depth),
//! decoded from bytes, so the CLI's files and the page's dropped files go through the same check.

use std::io::Cursor;

use super::{CloudError, DepthImage};

/// A decoded depth image that owns its values.
#[derive(Debug, Clone, PartialEq)]
pub struct DepthPng {
    pub width: usize,
    pub height: usize,
    pub values: Vec<u16>,
}

fn problem(error: impl std::fmt::Display) -> CloudError {
    CloudError::DepthPng(error.to_string())
}

impl DepthPng {
    /// Decodes a 16-bit grayscale PNG (with or without alpha: the alpha is dropped).
    pub fn decode(bytes: &[u8]) -> Result<Self, CloudError> {
        let mut reader = png::Decoder::new(Cursor::new(bytes))
            .read_info()
            .map_err(problem)?;
        let (color, depth) = reader.output_color_type();
        let channels = match (color, depth) {
            (png::ColorType::Grayscale, png::BitDepth::Sixteen) => 1,
            (png::ColorType::GrayscaleAlpha, png::BitDepth::Sixteen) => 2,
            _ => {
                return Err(problem(format!(
                    "the PNG is {color:?} with {} bits per channel, not a 16-bit grayscale depth image (0 = no depth)",
                    depth as u8
                )));
            }
        };
        let size = reader
            .output_buffer_size()
            .ok_or_else(|| problem("the PNG is too large"))?;
        let mut buffer = vec![0u8; size];
        let frame = reader.next_frame(&mut buffer).map_err(problem)?;
        let (width, height) = (frame.width as usize, frame.height as usize);
        let values = buffer[..frame.buffer_size()]
            .chunks_exact(2 * channels)
            .map(|px| u16::from_be_bytes([px[0], px[1]]))
            .collect::<Vec<_>>();
        if values.len() != width * height {
            return Err(problem(format!(
                "{} values for a {width}x{height} image",
                values.len()
            )));
        }
        Ok(Self {
            width,
            height,
            values,
        })
    }

    pub fn image(&self) -> DepthImage<'_> {
        DepthImage {
            width: self.width,
            height: self.height,
            values: &self.values,
        }
    }
}
