// Point cloud: one quad (two triangles) per point, `point_size` pixels wide, coloured by the
// point's RGB or by its depth (z) on a blue -> green -> red ramp.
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
// The points, one texel each (point_texture.rs): x, y, z as f32 bits, then RGBA8 (r in the low byte).
@group(0) @binding(1) var points: texture_2d<u32>;

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) color: vec4<f32>,
};

// A point's quad is four vertices of an indexed draw (two triangles sharing two corners; no instancing:
// point_texture.rs says why): vertex 4p + c is point p's corner c, whose two bits are x and y.
@vertex
fn vs_main(@builtin(vertex_index) vertex: u32) -> VertexOut {
    let point = vertex >> 2u;
    let width = textureDimensions(points).x;
    let texel = textureLoad(points, vec2<u32>(point % width, point / width), 0);
    let position = bitcast<vec3<f32>>(texel.xyz);
    let color = vec3<f32>(f32(texel.w & 0xffu), f32((texel.w >> 8u) & 0xffu), f32((texel.w >> 16u) & 0xffu)) / 255.0;
    let unit = vec2<f32>(f32(vertex & 1u), f32((vertex >> 1u) & 1u)) * 2.0 - 1.0;
    var clip = u.view_proj * vec4<f32>(position, 1.0);
    let offset = unit * u.point_size_px / u.viewport_px * clip.w;
    clip = vec4<f32>(clip.xy + offset, clip.zw);
    var rgb = color;
    if (u.color_by_depth > 0.5) {
        let t = clamp((position.z - u.depth_range.x) / max(u.depth_range.y - u.depth_range.x, 1e-6), 0.0, 1.0);
        rgb = vec3<f32>(t, 1.0 - abs(2.0 * t - 1.0), 1.0 - t);
    }
    if (u.to_linear > 0.5) {
        rgb = pow(rgb, vec3<f32>(2.2));
    }
    var out: VertexOut;
    out.clip = clip;
    out.color = vec4<f32>(rgb, 1.0);
    return out;
}

// Reference lines (grid, axes, the TOF board): plain coloured line segments.
@vertex
fn vs_line(@location(0) position: vec3<f32>, @location(1) color: vec4<f32>) -> VertexOut {
    var rgb = color.rgb;
    if (u.to_linear > 0.5) {
        rgb = pow(rgb, vec3<f32>(2.2));
    }
    var out: VertexOut;
    out.clip = u.view_proj * vec4<f32>(position, 1.0);
    out.color = vec4<f32>(rgb, 1.0);
    return out;
}

@fragment
fn fs_main(input: VertexOut) -> @location(0) vec4<f32> {
    return input.color;
}
