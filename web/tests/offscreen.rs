//! The point-cloud pipeline rendered offscreen and read back, on WebGPU and on WebGL2 (headless Chromium
//! on SwiftShader: `wasm-pack test --headless --chrome web --test offscreen`): a known cloud — a red square
//! of points in front of the camera — lands in the middle of the picture in its colour, the rest is the
//! view's background, and both backends draw the same picture; nearer points hide farther ones whatever
//! their order in the cloud, and hide the reference lines behind them.
#![cfg(target_arch = "wasm32")]
#![cfg(test)]

use cobotsense_core::cloud::PointCloud;
use cobotsense_web::cloud_view::orbit::Orbit;
use cobotsense_web::cloud_view::renderer::{BACKGROUND, ColorBy, Renderer};
use cobotsense_web::cloud_view::scene::LineVertex;
use wasm_bindgen::JsCast;
use wasm_bindgen_test::*;

wasm_bindgen_test_configure!(run_in_browser);

const WIDTH: u32 = 96;
const HEIGHT: u32 = 64;

/// A square of 41 x 41 points `side` m wide centred on the optical axis, `z` m ahead (camera frame: x
/// right, y down, z forward), all `rgb`, added to `cloud`.
fn square(cloud: &mut PointCloud, side: f32, z: f32, rgb: [u8; 3]) {
    for i in 0..41 {
        for j in 0..41 {
            let (x, y) = (side * (i as f32 / 40.0 - 0.5), side * (j as f32 / 40.0 - 0.5));
            cloud.positions.push([x, y, z]);
            cloud.colors.push(rgb);
        }
    }
}

/// 41 x 41 red points on a 0.2 m square, 1 m ahead.
fn red_square() -> PointCloud {
    let mut cloud = PointCloud::default();
    square(&mut cloud, 0.2, 1.0, [255, 0, 0]);
    cloud
}

async fn render(backends: wgpu::Backends) -> (&'static str, Vec<u8>) {
    let cloud = red_square();
    let (lo, hi) = cloud.bounds().unwrap();
    render_scene(backends, &cloud, &[], Orbit::framing(lo, hi)).await
}

/// `cloud` and the reference `lines` drawn offscreen from `orbit` (3 px points, RGB colours).
async fn render_scene(
    backends: wgpu::Backends,
    cloud: &PointCloud,
    lines: &[LineVertex],
    orbit: Orbit,
) -> (&'static str, Vec<u8>) {
    let document = web_sys::window().unwrap().document().unwrap();
    let canvas: web_sys::HtmlCanvasElement = document.create_element("canvas").unwrap().dyn_into().unwrap();
    canvas.set_width(WIDTH);
    canvas.set_height(HEIGHT);
    document.body().unwrap().append_child(&canvas).unwrap();
    let mut renderer = Renderer::with_backends(canvas, backends)
        .await
        .unwrap_or_else(|problem| panic!("{backends:?}: {problem}"));
    renderer.upload(cloud, &mut Vec::new());
    renderer.upload_lines(lines, &mut Vec::new());
    let view_proj = orbit.view_proj(WIDTH as f32 / HEIGHT as f32);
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

/// The colour at pixel (x, y).
fn at(rgba: &[u8], x: u32, y: u32) -> [u8; 3] {
    let n = ((y * WIDTH + x) * 4) as usize;
    [rgba[n], rgba[n + 1], rgba[n + 2]]
}

#[wasm_bindgen_test]
async fn nearer_points_hide_farther_ones_and_the_lines_behind_them_on_both_backends() {
    const RED: [u8; 3] = [255, 0, 0];
    const BLUE: [u8; 3] = [0, 0, 255];
    const GREEN: [u8; 4] = [0, 255, 0, 255];
    // A red square 1 m ahead in front of a wider blue one at 1.4 m, and a green line across both at 1.2 m.
    let (mut red_first, mut blue_first) = (PointCloud::default(), PointCloud::default());
    square(&mut red_first, 0.2, 1.0, RED);
    square(&mut red_first, 0.5, 1.4, BLUE);
    square(&mut blue_first, 0.5, 1.4, BLUE);
    square(&mut blue_first, 0.2, 1.0, RED);
    let line = [
        LineVertex {
            position: [-0.2, 0.0, 1.2],
            color: GREEN,
        },
        LineVertex {
            position: [0.2, 0.0, 1.2],
            color: GREEN,
        },
    ];
    let (lo, hi) = blue_first.bounds().unwrap();
    let orbit = Orbit::framing(lo, hi);
    for backends in [wgpu::Backends::BROWSER_WEBGPU, wgpu::Backends::GL] {
        for (order, cloud) in [("red first", &red_first), ("blue first", &blue_first)] {
            let (backend, rgba) = render_scene(backends, cloud, &line, orbit).await;
            let (cx, cy) = (WIDTH / 2, HEIGHT / 2);
            // The middle is the red square's.
            assert_eq!(at(&rgba, cx, cy), RED, "{backend}, {order}: the middle");
            // The line's row (one pixel high, either side of the middle): the line over the blue square
            // either side of the red one, hidden behind the red one.
            let line_row = |y: u32| (0..WIDTH).map(|x| at(&rgba, x, y)).collect::<Vec<_>>();
            let green_in = |row: &[[u8; 3]]| row.iter().filter(|c| **c == [0, 255, 0]).count();
            let row = (cy - 3..cy + 3)
                .map(line_row)
                .max_by_key(|row| green_in(row))
                .unwrap();
            let green = green_in(&row);
            assert!(
                green >= 4,
                "{backend}, {order}: {green} green pixels on the line's row"
            );
            let red = row.iter().filter(|c| **c == RED).count();
            assert!(red >= 6, "{backend}, {order}: {red} red pixels on the line's row");
            let red_from = row.iter().position(|c| *c == RED).unwrap_or(0);
            assert_eq!(
                row[red_from - 1],
                [0, 255, 0],
                "{backend}, {order}: left of the red square"
            );
            // The blue square around the red one.
            let above = (0..cy).rev().map(|y| at(&rgba, cx, y)).find(|c| *c != RED);
            assert_eq!(above, Some(BLUE), "{backend}, {order}: above the red square");
        }
    }
}
