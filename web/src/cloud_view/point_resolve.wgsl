// The compute-drawn points (point_raster.wgsl) onto the view's render target: one triangle over the whole
// target; a pixel with a point gets its colour and its depth (so the reference lines drawn after it are
// hidden behind nearer points), a pixel without one keeps the cleared background.
@group(0) @binding(1) var<storage, read> depth: array<u32>;
@group(0) @binding(2) var<storage, read> color: array<u32>;

@vertex
fn vs_cover(@builtin(vertex_index) vertex: u32) -> @builtin(position) vec4<f32> {
    let corner = vec2<f32>(f32((vertex << 1u) & 2u), f32(vertex & 2u));
    return vec4<f32>(corner * 2.0 - 1.0, 0.0, 1.0);
}

struct Resolved {
    @location(0) color: vec4<f32>,
    @builtin(frag_depth) depth: f32,
};

@fragment
fn fs_resolve(@builtin(position) position: vec4<f32>) -> Resolved {
    let pixel = u32(position.y) * u32(u.viewport_px.x) + u32(position.x);
    let key = depth[pixel];
    if (key == 0u) {
        discard;
    }
    var out: Resolved;
    out.color = unpack4x8unorm(color[pixel]);
    out.depth = bitcast<f32>(0xffffffffu - key);
    return out;
}
