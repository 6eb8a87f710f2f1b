//! The point cloud view (seed 004): the live pseudo-depth cloud of the camera frames, drawn with wgpu
//! (WebGPU, or WebGL2 where WebGPU is missing; the backend is shown), with an orbit / pan / zoom camera,
//! point size and colour by RGB or depth, and the numbers of the seed's Table 1 (points, build ms, render
//! ms, FPS, refresh delay).
//!
//! Plain, tested natively: `depth_files`, `feed`, `orbit`, `scene` and `scene_lines` (the reference
//! lines), `uniforms` (the shaders' uniform block). wasm32 only: `renderer` (with `point_raster`,
//! WebGPU's points drawn by compute shaders, and `bindings`, the pipelines' shared pieces: both also
//! natively with the `native-gpu` feature, for their Vulkan benchmark); the panel (`panel`, with
//! `stats`, and `file_drop` reading the dropped files), its per-frame steps (`view_loop`, over
//! `view_state`, with `table_one` for a Table 1 run) and the `requestAnimationFrame` loop running them
//! (`animation_loop`); `bench`, the renderer alone for the benchmark against three.js.

pub mod depth_files;
pub mod feed;
pub mod orbit;
pub mod scene;
pub mod scene_lines;
pub mod uniforms;

#[cfg(target_arch = "wasm32")]
mod animation_loop;
#[cfg(target_arch = "wasm32")]
pub mod bench;
#[cfg(any(target_arch = "wasm32", feature = "native-gpu"))]
pub mod bindings;
#[cfg(target_arch = "wasm32")]
mod file_drop;
#[cfg(target_arch = "wasm32")]
mod panel;
#[cfg(any(target_arch = "wasm32", feature = "native-gpu"))]
pub mod point_raster;
#[cfg(target_arch = "wasm32")]
pub mod renderer;
#[cfg(target_arch = "wasm32")]
mod stats;
#[cfg(target_arch = "wasm32")]
mod table_one;
#[cfg(target_arch = "wasm32")]
mod view_loop;
#[cfg(target_arch = "wasm32")]
mod view_state;

#[cfg(target_arch = "wasm32")]
pub use panel::CloudPanel;
#[cfg(target_arch = "wasm32")]
pub use stats::CloudStats;
