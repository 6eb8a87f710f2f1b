// The cloud's points on WebGPU, drawn by compute shaders instead of the rasteriser (point_raster.rs says
// why): each point is a square of `point_size_px` pixels around where it projects, the pixels whose
// centres fall inside it, as a quad of two triangles or a GL point sprite would cover. Two passes over the
// points: `depth_pass` keeps each pixel's nearest depth, `color_pass` writes the colour of the point that
// holds it. A pixel's depth is stored as `0xffffffff - bits(z)` (z in 0..1, whose f32 bits grow with z),
// so the nearest point has the largest key, `atomicMax` keeps it, and 0 (the cleared buffer) is "no point".
// The points, one vec4<u32> each (point_raster.rs): x, y, z as f32 bits, then RGBA8 (r in the low byte).
@group(0) @binding(1) var<storage, read> points: array<vec4<u32>>;
@group(0) @binding(2) var<storage, read_write> depth: array<atomic<u32>>;
@group(0) @binding(3) var<storage, read_write> color: array<u32>;

const WORKGROUP: u32 = 128u;
/// The widest point drawn, px (the panel offers 1-8).
const MAX_POINT_PX: f32 = 32.0;
/// The f32 bits of 1.0: larger bit patterns are depths outside 0..1, negative ones (-0.0 included) and NaN.
const ONE_BITS: u32 = 0x3f800000u;

/// The pixels a point covers: x0, y0 (first), x1, y1 (past the last), and its depth key.
struct Footprint {
    first: vec2<i32>,
    end: vec2<i32>,
    key: u32,
};

fn point_index(id: vec3<u32>, groups: vec3<u32>) -> u32 {
    return id.x + id.y * groups.x * WORKGROUP;
}

/// Where point `i` lands, or a footprint with no pixels where it is behind the camera, outside the depth
/// range or off the screen.
fn footprint(i: u32) -> Footprint {
    var none: Footprint;
    let clip = u.view_proj * vec4<f32>(bitcast<vec3<f32>>(points[i].xyz), 1.0);
    if (!(clip.w > 0.0)) {
        return none;
    }
    let ndc = clip.xyz / clip.w;
    let z_bits = bitcast<u32>(ndc.z);
    let half = clamp(u.point_size_px, 0.0, MAX_POINT_PX) * 0.5;
    let px = vec2<f32>((ndc.x * 0.5 + 0.5) * u.viewport_px.x, (0.5 - ndc.y * 0.5) * u.viewport_px.y);
    let on_screen = all(px > vec2<f32>(-half)) && all(px < u.viewport_px + half);
    if (z_bits > ONE_BITS || !on_screen) {
        return none;
    }
    let size = vec2<i32>(u.viewport_px);
    var out: Footprint;
    out.first = max(vec2<i32>(ceil(px - half - 0.5)), vec2<i32>(0));
    out.end = min(vec2<i32>(ceil(px + half - 0.5)), size);
    out.key = 0xffffffffu - z_bits;
    return out;
}

@compute @workgroup_size(WORKGROUP)
fn depth_pass(@builtin(global_invocation_id) id: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    let i = point_index(id, groups);
    if (i >= arrayLength(&points)) {
        return;
    }
    let at = footprint(i);
    let width = u32(u.viewport_px.x);
    for (var y = at.first.y; y < at.end.y; y++) {
        for (var x = at.first.x; x < at.end.x; x++) {
            let pixel = u32(y) * width + u32(x);
            // A plain load first: most points are behind one already drawn, and the atomic is the cost.
            if (atomicLoad(&depth[pixel]) < at.key) {
                atomicMax(&depth[pixel], at.key);
            }
        }
    }
}

/// Point `i`'s colour as RGBA8: its RGB, or its depth (z) on a blue -> green -> red ramp.
fn point_color(i: u32) -> u32 {
    let texel = points[i];
    var rgb = unpack4x8unorm(texel.w).rgb;
    if (u.color_by_depth > 0.5) {
        let z = bitcast<f32>(texel.z);
        let t = clamp((z - u.depth_range.x) / max(u.depth_range.y - u.depth_range.x, 1e-6), 0.0, 1.0);
        rgb = vec3<f32>(t, 1.0 - abs(2.0 * t - 1.0), 1.0 - t);
    }
    if (u.to_linear > 0.5) {
        rgb = pow(rgb, vec3<f32>(2.2));
    }
    return pack4x8unorm(vec4<f32>(rgb, 1.0));
}

@compute @workgroup_size(WORKGROUP)
fn color_pass(@builtin(global_invocation_id) id: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    let i = point_index(id, groups);
    if (i >= arrayLength(&points)) {
        return;
    }
    let at = footprint(i);
    let width = u32(u.viewport_px.x);
    let rgba = point_color(i);
    for (var y = at.first.y; y < at.end.y; y++) {
        for (var x = at.first.x; x < at.end.x; x++) {
            let pixel = u32(y) * width + u32(x);
            if (atomicLoad(&depth[pixel]) == at.key) {
                color[pixel] = rgba;
            }
        }
    }
}
