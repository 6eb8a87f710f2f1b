//! Frames -> the model's float input tensor: resize, layout (NHWC/NCHW) and normalisation.

use super::card::{Input, Layout};
use super::resize::Resizer;
use crate::vision::ColorFrame;

/// The way from a frame to a model's input tensor (Pillow-exact resize, then [`fill_input`]), with its
/// buffers kept from frame to frame.
#[derive(Debug, Clone, Default)]
pub struct ModelInput {
    resizer: Resizer,
    rgb: Vec<u8>,
    tensor: Vec<f32>,
}

impl ModelInput {
    /// `frame` as the tensor `input` describes.
    pub fn prepare(&mut self, frame: &impl ColorFrame, input: &Input) -> &[f32] {
        self.resizer
            .resize(frame, input.width, input.height, &mut self.rgb);
        fill_input(&self.rgb, input, &mut self.tensor);
        &self.tensor
    }
}

/// Fills `out` with `rgb` (packed, `input.width` x `input.height`) as the model's input tensor.
pub(crate) fn fill_input(rgb: &[u8], input: &Input, out: &mut Vec<f32>) {
    let pixels = input.width * input.height;
    out.resize(pixels * 3, 0.0);
    let (mean, std) = (input.normalisation.mean, input.normalisation.std);
    let value = |px: u8, c: usize| (f32::from(px) - mean[c]) / std[c];
    let (rgb, _) = rgb.as_chunks::<3>();
    match input.layout {
        Layout::Nhwc => {
            for (px, x) in rgb.iter().zip(out.as_chunks_mut::<3>().0) {
                *x = [value(px[0], 0), value(px[1], 1), value(px[2], 2)];
            }
        }
        Layout::Nchw => {
            for (c, plane) in out.chunks_exact_mut(pixels).enumerate() {
                for (px, x) in rgb.iter().zip(plane) {
                    *x = value(px[c], c);
                }
            }
        }
    }
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;
    use crate::models::card::Normalisation;

    fn input(layout: Layout) -> Input {
        Input {
            name: "image".into(),
            width: 2,
            height: 1,
            layout,
            normalisation: Normalisation {
                mean: [127.5; 3],
                std: [127.5; 3],
            },
        }
    }

    #[test]
    fn layouts_place_channels_where_the_model_expects_them() {
        let rgb = [0, 255, 0, 255, 0, 255];
        let mut out = Vec::new();
        fill_input(&rgb, &input(Layout::Nhwc), &mut out);
        assert_eq!(out, [-1.0, 1.0, -1.0, 1.0, -1.0, 1.0]);
        fill_input(&rgb, &input(Layout::Nchw), &mut out);
        assert_eq!(out, [-1.0, 1.0, 1.0, -1.0, -1.0, 1.0]);
    }
}
