// Point cloud: one instanced quad (two triangles) per point, `point_size` pixels wide, coloured by the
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

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) color: vec4<f32>,
};

@vertex
fn vs_main(@location(0) position: vec3<f32>, @location(1) color: vec4<f32>, @builtin(vertex_index) corner: u32) -> VertexOut {
    var offsets = array<vec2<f32>, 6>(
        vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, -1.0), vec2<f32>(1.0, 1.0),
        vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, 1.0), vec2<f32>(-1.0, 1.0),
    );
    var clip = u.view_proj * vec4<f32>(position, 1.0);
    let offset = offsets[corner] * u.point_size_px / u.viewport_px * clip.w;
    clip = vec4<f32>(clip.xy + offset, clip.zw);
    var rgb = color.rgb;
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
