//! Depth images to coloured point clouds (seed 004): the pinhole model x = (u-cx)·z/fx, y = (v-cy)·z/fy,
//! z = d(u,v), for real depth images (16-bit, `depth_scale` units per metre, 0 = invalid, truncation) and
//! for the seed's pseudo-depth (gray level / 255, fx = fy = 500, centre w/2, h/2). Points in the camera
//! frame (x right, y down, z forward, metres), in row-major pixel order like Open3D; optional stride and
//! voxel downsampling; binary PLY out. One pass, buffers reused, no per-point allocation.

mod build;
mod depth_png;
mod intrinsics;
mod ply;
mod voxel;

pub use build::{ColorFrameDyn, DepthImage, PointCloud, from_depth, gray_of, pseudo_depth};
pub use depth_png::DepthPng;
pub use intrinsics::{CloudError, Intrinsics};
pub use ply::to_ply;
pub use voxel::voxel_downsample;

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests;
