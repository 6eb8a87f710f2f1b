//! Binary PLY (`binary_little_endian 1.0`, `float x y z`, `uchar red green blue`), as docs/cli.md states
//! it; opens in Open3D, MeshLab, CloudCompare.

use super::PointCloud;

/// The whole PLY file for `cloud`.
pub fn to_ply(cloud: &PointCloud) -> Vec<u8> {
    let header = format!(
        "ply\nformat binary_little_endian 1.0\ncomment made by cobotsense\nelement vertex {}\n\
         property float x\nproperty float y\nproperty float z\n\
         property uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n",
        cloud.len()
    );
    let mut bytes = Vec::with_capacity(header.len() + cloud.len() * 15);
    bytes.extend_from_slice(header.as_bytes());
    for (p, c) in cloud.positions.iter().zip(&cloud.colors) {
        for v in p {
            bytes.extend_from_slice(&v.to_le_bytes());
        }
        bytes.extend_from_slice(c);
    }
    bytes
}
