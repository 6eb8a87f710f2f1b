//! The point-cloud pipeline rendered offscreen and read back, on WebGPU and on WebGL2 (headless Chromium
//! on SwiftShader: `wasm-pack test --headless --chrome web --test offscreen`): a known cloud — a red square
//! of points in front of the camera — lands in the middle of the picture in its colour, the rest is the
//! view's background, and both backends draw the same picture.
#![cfg(target_arch = "wasm32")]
#![cfg(test)]

use cobotsense_core::cloud::PointCloud;
use cobotsense_web::cloud_view::orbit::Orbit;
use cobotsense_web::cloud_view::renderer::{BACKGROUND, ColorBy, Renderer};
use wasm_bindgen::JsCast;
use wasm_bindgen_test::*;

wasm_bindgen_test_configure!(run_in_browser);

const WIDTH: u32 = 96;
const HEIGHT: u32 = 64;

/// 41 x 41 red points on a 0.2 m square, 1 m ahead (camera frame: x right, y down, z forward).
fn red_square() -> PointCloud {
    let mut cloud = PointCloud::default();
    for i in 0..41 {
        for j in 0..41 {
            let (x, y) = (-0.1 + 0.005 * i as f32, -0.1 + 0.005 * j as f32);
            cloud.positions.push([x, y, 1.0]);
            cloud.colors.push([255, 0, 0]);
        }
    }
    cloud
}

async fn render(backends: wgpu::Backends) -> (&'static str, Vec<u8>) {
    let document = web_sys::window().unwrap().document().unwrap();
    let canvas: web_sys::HtmlCanvasElement = document.create_element("canvas").unwrap().dyn_into().unwrap();
    canvas.set_width(WIDTH);
    canvas.set_height(HEIGHT);
    document.body().unwrap().append_child(&canvas).unwrap();
    let mut renderer = Renderer::with_backends(canvas, backends)
        .await
        .unwrap_or_else(|problem| panic!("{backends:?}: {problem}"));
    let cloud = red_square();
    renderer.upload(&cloud, &mut Vec::new());
    let (lo, hi) = cloud.bounds().unwrap();
    let view_proj = Orbit::framing(lo, hi).view_proj(WIDTH as f32 / HEIGHT as f32);
    let rgba = renderer
        .render_to_rgba(&view_proj, 3.0, ColorBy::Rgb)
        .await
        .unwrap_or_else(|problem| panic!("{backends:?}: {problem}"));
    (renderer.backend, rgba)
}

/// (red pixels, their bounding box x0, y0, x1, y1, background pixels).
fn census(rgba: &[u8]) -> (usize, [u32; 4], usize) {
    let background = [BACKGROUND.r, BACKGROUND.g, BACKGROUND.b].map(|c| (c * 255.0).round() as i32);
    let (mut red, mut bg, mut bbox) = (0, 0, [u32::MAX, u32::MAX, 0, 0]);
    for (n, px) in rgba.chunks_exact(4).enumerate() {
        let (x, y) = (n as u32 % WIDTH, n as u32 / WIDTH);
        let [r, g, b] = [px[0], px[1], px[2]].map(i32::from);
        if r > 200 && g < 40 && b < 40 {
            red += 1;
            bbox = [bbox[0].min(x), bbox[1].min(y), bbox[2].max(x), bbox[3].max(y)];
        } else if (r - background[0]).abs() <= 2
            && (g - background[1]).abs() <= 2
            && (b - background[2]).abs() <= 2
        {
            bg += 1;
        }
    }
    (red, bbox, bg)
}

fn check(backend: &str, rgba: &[u8]) -> (usize, [u32; 4]) {
    assert_eq!(rgba.len(), (WIDTH * HEIGHT * 4) as usize, "{backend}");
    let (red, [x0, y0, x1, y1], background) = census(rgba);
    let total = (WIDTH * HEIGHT) as usize;
    // The square is drawn, in its colour, and everything else is the background.
    assert!(red > total / 20, "{backend}: {red} red pixels of {total}");
    assert_eq!(
        red + background,
        total,
        "{backend}: {red} red + {background} background of {total}"
    );
    // In the middle: its box is centred within 3 px and leaves a margin on every side.
    let (cx, cy) = ((x0 + x1) as f32 / 2.0, (y0 + y1) as f32 / 2.0);
    assert!(
        (cx - (WIDTH - 1) as f32 / 2.0).abs() <= 3.0,
        "{backend}: centre x {cx}"
    );
    assert!(
        (cy - (HEIGHT - 1) as f32 / 2.0).abs() <= 3.0,
        "{backend}: centre y {cy}"
    );
    assert!(
        x0 > 2 && y0 > 2 && x1 < WIDTH - 3 && y1 < HEIGHT - 3,
        "{backend}: box {x0},{y0}-{x1},{y1}"
    );
    (red, [x0, y0, x1, y1])
}

#[wasm_bindgen_test]
async fn the_pipeline_draws_a_known_cloud_offscreen_on_webgpu_and_webgl2_alike() {
    let (webgpu, on_webgpu) = render(wgpu::Backends::BROWSER_WEBGPU).await;
    assert_eq!(webgpu, "webgpu");
    let (webgl, on_webgl) = render(wgpu::Backends::GL).await;
    assert_eq!(webgl, "webgl");
    let (red_gpu, box_gpu) = check(webgpu, &on_webgpu);
    let (red_gl, box_gl) = check(webgl, &on_webgl);
    // The same picture on both: the same box within a pixel, the same area within 10 %.
    for (a, b) in box_gpu.iter().zip(&box_gl) {
        assert!(
            a.abs_diff(*b) <= 1,
            "webgpu box {box_gpu:?}, webgl box {box_gl:?}"
        );
    }
    assert!(
        red_gpu.abs_diff(red_gl) * 10 <= red_gpu.max(red_gl),
        "red: webgpu {red_gpu}, webgl {red_gl}"
    );
}
