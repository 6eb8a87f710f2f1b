//! The point cloud view (seed 004): the live pseudo-depth cloud of the camera frames, drawn with wgpu
//! (WebGPU, or WebGL2 where WebGPU is missing; the backend is shown), with an orbit / pan / zoom camera,
//! point size and colour by RGB or depth, and the numbers of the seed's Table 1 (points, build ms, render
//! ms, FPS, refresh delay). `orbit` and `feed` are plain; the renderer and panel are wasm32 only.

pub mod depth_files;
pub mod feed;
pub mod orbit;
pub mod scene;

#[cfg(target_arch = "wasm32")]
mod file_drop;
#[cfg(target_arch = "wasm32")]
mod panel;
#[cfg(target_arch = "wasm32")]
pub mod renderer;

#[cfg(target_arch = "wasm32")]
pub use panel::{CloudPanel, CloudStats};
