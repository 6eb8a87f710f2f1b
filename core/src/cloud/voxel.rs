//! Voxel-grid downsampling: one point per occupied voxel, at the mean position and colour of its points
//! (Open3D's `voxel_down_sample`), in the order voxels are first seen.

use std::collections::HashMap;

use super::{CloudError, PointCloud};

/// `cloud` reduced to one point per `size_m` cube, into `out` (cleared first).
pub fn voxel_downsample(cloud: &PointCloud, size_m: f32, out: &mut PointCloud) -> Result<(), CloudError> {
    if !(size_m.is_finite() && size_m > 0.0) {
        return Err(CloudError::Voxel(size_m));
    }
    out.clear();
    let mut index: HashMap<[i32; 3], usize> = HashMap::with_capacity(cloud.len() / 4);
    let mut sums: Vec<([f64; 3], [u32; 3], u32)> = Vec::new();
    for (p, c) in cloud.positions.iter().zip(&cloud.colors) {
        let key = p.map(|v| (v / size_m).floor() as i32);
        let slot = *index.entry(key).or_insert_with(|| {
            sums.push(([0.0; 3], [0; 3], 0));
            sums.len() - 1
        });
        let (position, color, n) = &mut sums[slot];
        for axis in 0..3 {
            position[axis] += f64::from(p[axis]);
            color[axis] += u32::from(c[axis]);
        }
        *n += 1;
    }
    for (position, color, n) in sums {
        out.positions.push(position.map(|v| (v / f64::from(n)) as f32));
        out.colors.push(color.map(|v| (v / n) as u8));
    }
    Ok(())
}
