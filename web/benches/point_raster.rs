//! The 3D view's WebGPU point drawing (`cloud_view::point_raster`: the two compute passes and the resolve,
//! the app's own code) natively on Vulkan: frame time for the points of `scripts/bench_cloud_view.sh` (a
//! grid over a waved surface 2 m ahead, RGB colours from the grid position, 3 px points, the camera turned a
//! little every frame) at 19 200, 307 200 and 2 000 000 points, on a 640x480 target (the browser bench's)
//! and a 1920x1080 one. Issue 21's goal on a machine with a GPU: 2 M points at 60 FPS or more.
//!
//! `scripts/bench_cloud_native.sh` runs it (`cargo bench -p cobotsense-web --features native-gpu --bench
//! point_raster`); it uses the first Vulkan adapter wgpu finds (`VK_ICD_FILENAMES` picks one; without a GPU,
//! Chromium's SwiftShader). A frame is timed from its uniforms' write to the GPU having finished it
//! (`device.poll(Wait)`), so frames do not overlap: what one frame costs, not the pipelined throughput.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "a bench: a panic is a failed run with its message"
)]

use std::future::Future;
use std::pin::pin;
use std::task::{Context, Poll, Waker};
use std::time::Instant;

use cobotsense_web::cloud_view::bindings::{Readback, frame_pass, render_target};
use cobotsense_web::cloud_view::orbit::Orbit;
use cobotsense_web::cloud_view::point_raster::{POINT_BYTES, PointRaster, required_limits};
use cobotsense_web::cloud_view::uniforms::Uniforms;

const GRIDS: [(usize, usize); 3] = [(160, 120), (640, 480), (1600, 1250)];
const TARGETS: [(u32, u32); 2] = [(640, 480), (1920, 1080)];
const POINT_PX: f32 = 3.0;
const WARMUP: usize = 5;
const FRAMES: usize = 60;
const YAW_PER_FRAME: f32 = 0.004;
const FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// wgpu's native futures are ready at once: polls `future` once.
fn ready<T>(future: impl Future<Output = T>) -> T {
    match pin!(future)
        .as_mut()
        .poll(&mut Context::from_waker(Waker::noop()))
    {
        Poll::Ready(value) => value,
        Poll::Pending => panic!("a native wgpu future was not ready"),
    }
}

/// The browser bench's points (tests/bench/cloud/bench.mjs), packed as `point_raster` reads them, and
/// their bounds.
fn grid((cols, rows): (usize, usize)) -> (Vec<u8>, [f32; 3], [f32; 3]) {
    let mut packed = Vec::with_capacity(cols * rows * POINT_BYTES);
    let (mut lo, mut hi) = ([f32::MAX; 3], [f32::MIN; 3]);
    for v in 0..rows {
        for u in 0..cols {
            let (fu, fv) = (u as f32 / (cols - 1) as f32, v as f32 / (rows - 1) as f32);
            let wave = (6.0 * u as f32 / cols as f32).sin() * (6.0 * v as f32 / rows as f32).cos();
            let position = [(fu - 0.5) * 1.6, (fv - 0.5) * 1.2, 2.0 + 0.15 * wave];
            for (axis, value) in position.iter().enumerate() {
                lo[axis] = lo[axis].min(*value);
                hi[axis] = hi[axis].max(*value);
                packed.extend_from_slice(&value.to_le_bytes());
            }
            packed.extend_from_slice(&[(255.0 * fu).round() as u8, (255.0 * fv).round() as u8, 128, 255]);
        }
    }
    (packed, lo, hi)
}

fn target(device: &wgpu::Device, size: (u32, u32), format: wgpu::TextureFormat) -> wgpu::Texture {
    let label = if format == FORMAT { "frame" } else { "depth" };
    render_target(device, label, size, format, wgpu::TextureUsages::COPY_SRC)
}

/// The share of `frame`'s pixels that a point coloured (the clear colour is black, and every point has
/// blue 128): the bench times a picture, not an empty pass.
fn covered(device: &wgpu::Device, queue: &wgpu::Queue, frame: &wgpu::Texture) -> f64 {
    let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor::default());
    let readback = Readback::copy(device, &mut encoder, frame);
    queue.submit([encoder.finish()]);
    let slice = readback.buffer.slice(..);
    slice.map_async(wgpu::MapMode::Read, |result| result.expect("readback"));
    device
        .poll(wgpu::PollType::wait_indefinitely())
        .expect("the readback did not finish");
    let data = slice.get_mapped_range().expect("the readback is mapped");
    let blue = readback
        .rows(&data)
        .flat_map(|row| row.chunks_exact(4))
        .filter(|px| px[2] == 128)
        .count();
    blue as f64 / f64::from(frame.width() * frame.height())
}

/// Median and 95th percentile of `ms`.
fn median_p95(mut ms: Vec<f64>) -> (f64, f64) {
    ms.sort_by(f64::total_cmp);
    let at = |q: f64| ms[((ms.len() - 1) as f64 * q).round() as usize];
    (at(0.5), at(0.95))
}

fn main() {
    let instance = wgpu::Instance::new(wgpu::InstanceDescriptor {
        backends: wgpu::Backends::VULKAN,
        ..wgpu::InstanceDescriptor::new_without_display_handle()
    });
    let adapter = ready(instance.request_adapter(&wgpu::RequestAdapterOptions {
        power_preference: wgpu::PowerPreference::HighPerformance,
        ..Default::default()
    }))
    .expect("no Vulkan adapter (VK_ICD_FILENAMES names a driver; scripts/bench_cloud_native.sh falls back to SwiftShader)");
    let info = adapter.get_info();
    println!(
        "{} ({:?}, {}, {})",
        info.name, info.device_type, info.driver, info.driver_info
    );
    let (device, queue) = ready(adapter.request_device(&wgpu::DeviceDescriptor {
        label: Some("point raster bench"),
        required_limits: required_limits(&adapter.limits()),
        ..Default::default()
    }))
    .expect("no device with compute shaders and storage buffers");
    let uniforms = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("uniforms"),
        size: std::mem::size_of::<Uniforms>() as u64,
        usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    println!("points, 3 px | target | frame ms median (p95) | FPS (median) | frames | pixels covered");
    for size in TARGETS {
        let mut raster = PointRaster::new(&device, &uniforms, size, FORMAT, DEPTH_FORMAT);
        let (frame, depth) = (target(&device, size, FORMAT), target(&device, size, DEPTH_FORMAT));
        let view = |texture: &wgpu::Texture| texture.create_view(&wgpu::TextureViewDescriptor::default());
        let (frame_view, depth_view) = (view(&frame), view(&depth));
        for cells in GRIDS {
            let (packed, lo, hi) = grid(cells);
            let points = raster.write(&device, &queue, &packed);
            let mut orbit = Orbit::framing(lo, hi);
            let aspect = size.0 as f32 / size.1 as f32;
            let mut frame_ms = Vec::with_capacity(FRAMES);
            for n in 0..WARMUP + FRAMES {
                let started = Instant::now();
                orbit.yaw += YAW_PER_FRAME;
                let frame_uniforms = Uniforms::new(
                    &orbit.view_proj(aspect),
                    [size.0 as f32, size.1 as f32],
                    POINT_PX,
                    false,
                    [lo[2], hi[2]],
                    false,
                );
                queue.write_buffer(&uniforms, 0, bytemuck::bytes_of(&frame_uniforms));
                let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor::default());
                raster.encode(&mut encoder);
                {
                    let mut pass = frame_pass(&mut encoder, &frame_view, &depth_view, wgpu::Color::BLACK);
                    raster.resolve(&mut pass);
                }
                queue.submit([encoder.finish()]);
                device
                    .poll(wgpu::PollType::wait_indefinitely())
                    .expect("the GPU did not finish the frame");
                if n >= WARMUP {
                    frame_ms.push(started.elapsed().as_secs_f64() * 1e3);
                }
            }
            let share = covered(&device, &queue, &frame);
            assert!(
                share > 0.05,
                "{points} points covered {:.1} % of the frame",
                100.0 * share
            );
            let (median, p95) = median_p95(frame_ms);
            println!(
                "{points} | {}x{} | {median:.2} ({p95:.2}) | {:.0} | {FRAMES} | {:.0} %",
                size.0,
                size.1,
                1e3 / median,
                100.0 * share
            );
        }
    }
}
