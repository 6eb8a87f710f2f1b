#version 450
// The cloud's points on WebGL2 as GL point sprites, `point_size_px` pixels wide: one vertex per point
// (WGSL has no point size, so this stage is GLSL, for the GL backend only; the fragment stage is
// shader.wgsl's `fs_main`). The same uniforms (uniforms.wgsl) and colouring as point_raster.wgsl's `point_color`.
layout(set = 0, binding = 0) uniform Uniforms {
    mat4 view_proj;
    vec2 viewport_px;
    float point_size_px;
    float color_by_depth;
    vec2 depth_range;
    float to_linear;
    float _pad;
} u;

layout(location = 0) in vec3 position;
layout(location = 1) in vec4 color;
layout(location = 0) out vec4 v_color;

void main() {
    gl_Position = u.view_proj * vec4(position, 1.0);
    gl_PointSize = u.point_size_px;
    vec3 rgb = color.rgb;
    if (u.color_by_depth > 0.5) {
        float t = clamp((position.z - u.depth_range.x) / max(u.depth_range.y - u.depth_range.x, 1e-6), 0.0, 1.0);
        rgb = vec3(t, 1.0 - abs(2.0 * t - 1.0), 1.0 - t);
    }
    if (u.to_linear > 0.5) {
        rgb = pow(rgb, vec3(2.2));
    }
    v_color = vec4(rgb, 1.0);
}
