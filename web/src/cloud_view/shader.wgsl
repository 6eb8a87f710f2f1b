// The reference lines (grid, axes, the TOF board) as plain coloured line segments, and the fragment stage
// WebGL2's point sprites share (points_gl.vert). The renderer prepends uniforms.wgsl. WebGPU draws the
// points with compute shaders (point_raster.wgsl, point_resolve.wgsl).
struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) color: vec4<f32>,
};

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
