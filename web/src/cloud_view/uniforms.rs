//! The 3D view's uniform block, laid out byte for byte as `struct Uniforms` in `uniforms.wgsl`, so the
//! renderer writes it with `bytemuck::bytes_of`. Plain data, tested natively.
//!
//! WGSL's uniform layout rules for the types used here: `mat4x4<f32>` is 64 bytes aligned to 16,
//! `vec2<f32>` 8 bytes aligned to 8, `f32` 4 bytes aligned to 4, and the struct is aligned to its largest
//! member (16), so its size is a multiple of 16. The fields below are in the WGSL order, every one falls
//! on its WGSL offset with no implicit padding (`_pad` is the WGSL struct's own last member, filling it
//! to 96), and the compile-time checks below hold the offsets and the size to the shader's.

use std::mem::{offset_of, size_of};

/// Bytes of the WGSL `Uniforms` struct.
pub const UNIFORMS_BYTES: usize = 96;

/// What the shaders read each frame (`@group(0) @binding(0) var<uniform> u: Uniforms`).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Uniforms {
    /// WGSL `view_proj: mat4x4<f32>`, offset 0: column-major, as `Orbit::view_proj` gives it.
    view_proj: [f32; 16],
    /// WGSL `viewport_px: vec2<f32>`, offset 64: the render target's width and height, px.
    viewport_px: [f32; 2],
    /// WGSL `point_size_px: f32`, offset 72: a point's quad, px across.
    point_size_px: f32,
    /// WGSL `color_by_depth: f32`, offset 76: 1 colours points by depth, 0 by their RGB.
    color_by_depth: f32,
    /// WGSL `depth_range: vec2<f32>`, offset 80: the cloud's z range (near, far), m, for the depth ramp.
    depth_range: [f32; 2],
    /// WGSL `to_linear: f32`, offset 88: 1 when the surface is sRGB (colours are taken to linear).
    to_linear: f32,
    /// WGSL `_pad: f32`, offset 92: fills the struct to a multiple of 16 bytes.
    _pad: f32,
}

const _: () = assert!(size_of::<Uniforms>() == UNIFORMS_BYTES);
const _: () = assert!(offset_of!(Uniforms, view_proj) == 0);
const _: () = assert!(offset_of!(Uniforms, viewport_px) == 64);
const _: () = assert!(offset_of!(Uniforms, point_size_px) == 72);
const _: () = assert!(offset_of!(Uniforms, color_by_depth) == 76);
const _: () = assert!(offset_of!(Uniforms, depth_range) == 80);
const _: () = assert!(offset_of!(Uniforms, to_linear) == 88);
const _: () = assert!(offset_of!(Uniforms, _pad) == 92);
// GPU buffers are little-endian and `bytes_of` writes the target's order: the same on every target
// this runs on (wasm32, and x86-64 / aarch64 for the native tests).
const _: () = assert!(cfg!(target_endian = "little"));

/// A WGSL bool carried as an `f32` (the shader tests `> 0.5`).
fn flag(on: bool) -> f32 {
    if on { 1.0 } else { 0.0 }
}

impl Uniforms {
    /// The uniforms of one frame: the camera, the target size, point size, colouring, the depth range
    /// of the colour ramp, and whether colours go to linear for an sRGB surface.
    pub fn new(
        view_proj: &[f32; 16],
        viewport_px: [f32; 2],
        point_size_px: f32,
        color_by_depth: bool,
        depth_range: [f32; 2],
        to_linear: bool,
    ) -> Self {
        Self {
            view_proj: *view_proj,
            viewport_px,
            point_size_px,
            color_by_depth: flag(color_by_depth),
            depth_range,
            to_linear: flag(to_linear),
            _pad: 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use bytemuck::Zeroable;

    /// The renderer's hand-written packing that this struct replaced, kept as the reference: the
    /// matrix, then the frame's values, each as a little-endian f32.
    fn hand_packed(
        view_proj: &[f32; 16],
        (width, height): (u32, u32),
        point_size_px: f32,
        color_by_depth: bool,
        depth_range: [f32; 2],
        srgb: bool,
    ) -> Vec<u8> {
        let mut uniforms = Vec::with_capacity(96);
        let values = view_proj.iter().copied().chain([
            width as f32,
            height as f32,
            point_size_px,
            if color_by_depth { 1.0 } else { 0.0 },
            depth_range[0],
            depth_range[1],
            if srgb { 1.0 } else { 0.0 },
            0.0,
        ]);
        for v in values {
            uniforms.extend_from_slice(&v.to_le_bytes());
        }
        uniforms
    }

    #[test]
    fn uniform_bytes_match_the_hand_written_layout() {
        let view_proj: [f32; 16] = std::array::from_fn(|n| n as f32 * 0.25 - 1.5);
        for (color_by_depth, srgb) in [(false, false), (true, false), (false, true), (true, true)] {
            let uniforms = Uniforms::new(
                &view_proj,
                [640.0, 480.0],
                3.0,
                color_by_depth,
                [0.42, 2.75],
                srgb,
            );
            let bytes = bytemuck::bytes_of(&uniforms);
            assert_eq!(bytes.len(), UNIFORMS_BYTES);
            assert_eq!(
                bytes,
                hand_packed(&view_proj, (640, 480), 3.0, color_by_depth, [0.42, 2.75], srgb).as_slice(),
                "color_by_depth {color_by_depth}, srgb {srgb}"
            );
        }
        // The zeroed block the renderer starts its buffer with.
        assert_eq!(bytemuck::bytes_of(&Uniforms::zeroed()), &[0u8; UNIFORMS_BYTES]);
    }
}
