// The 3D view's uniform block (uniforms.rs lays it out byte for byte), shared by every WGSL module of the
// view (the renderer prepends it to each).
struct Uniforms {
    view_proj: mat4x4<f32>,
    viewport_px: vec2<f32>,
    point_size_px: f32,
    color_by_depth: f32,
    depth_range: vec2<f32>,
    // 1 when the surface is sRGB (WebGL): colours are taken to linear so both backends look the same.
    to_linear: f32,
    _pad: f32,
};

@group(0) @binding(0) var<uniform> u: Uniforms;
