//! Point clouds from the real RGB-D frames in `tests/data/rgbd/` against Open3D 0.20
//! (`refs/open3d_ref.json`: point counts, bounds, mean, first points) and MRPT's own cloud of the
//! bookshelf frame (every point within 1e-5 m).
#![cfg(not(target_arch = "wasm32"))]
#![cfg(test)]

#[path = "common/npy.rs"]
mod npy;
#[path = "common/npz.rs"]
mod npz;

use cobotsense_core::cloud::{DepthImage, Intrinsics, PointCloud, from_depth};
use serde_json::Value;

#[path = "../../tests/support/testdata.rs"]
mod testdata;

fn cloud_of(frame: &str) -> PointCloud {
    let dir = testdata::root().join("rgbd").join(frame);
    let intrinsics =
        Intrinsics::from_json(&std::fs::read_to_string(dir.join("intrinsics.json")).unwrap()).unwrap();
    let depth = image::open(dir.join("depth_mm.png")).unwrap().to_luma16();
    let image = DepthImage {
        width: depth.width() as usize,
        height: depth.height() as usize,
        values: depth.as_raw(),
    };
    let mut cloud = PointCloud::default();
    from_depth(&image, &intrinsics, None, 1, &mut cloud).unwrap();
    cloud
}

fn open3d(frame: &str) -> Value {
    let refs: Value = serde_json::from_str(
        &std::fs::read_to_string(testdata::root().join("refs/open3d_ref.json")).unwrap(),
    )
    .unwrap();
    refs[frame].clone()
}

fn xyz(value: &Value) -> [f64; 3] {
    let v: Vec<f64> = value
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    [v[0], v[1], v[2]]
}

fn assert_like_open3d(frame: &str, cloud: &PointCloud) {
    let reference = open3d(frame);
    assert_eq!(
        cloud.len() as u64,
        reference["n_points"].as_u64().unwrap(),
        "{frame}: point count"
    );
    let (lo, hi) = cloud.bounds().unwrap();
    for axis in 0..3 {
        let (want_lo, want_hi) = (
            xyz(&reference["min_xyz_m"])[axis],
            xyz(&reference["max_xyz_m"])[axis],
        );
        assert!(
            (f64::from(lo[axis]) - want_lo).abs() < 1e-5,
            "{frame} min[{axis}] {} vs {want_lo}",
            lo[axis]
        );
        assert!(
            (f64::from(hi[axis]) - want_hi).abs() < 1e-5,
            "{frame} max[{axis}] {} vs {want_hi}",
            hi[axis]
        );
    }
    let n = cloud.len() as f64;
    let mean = [0, 1, 2].map(|a| cloud.positions.iter().map(|p| f64::from(p[a])).sum::<f64>() / n);
    let want = xyz(&reference["mean_xyz_m"]);
    for axis in 0..3 {
        assert!(
            (mean[axis] - want[axis]).abs() < 1e-5,
            "{frame} mean[{axis}] {} vs {}",
            mean[axis],
            want[axis]
        );
    }
    for (i, point) in reference["first3_points"].as_array().unwrap().iter().enumerate() {
        for (ours, want) in cloud.positions[i].iter().zip(xyz(point)) {
            assert!((f64::from(*ours) - want).abs() < 1e-6, "{frame} point {i}");
        }
    }
}

#[test]
fn bookshelf_cloud_matches_open3d_and_every_point_matches_mrpt() {
    let cloud = cloud_of("mrpt_openni2_bookshelf");
    assert_like_open3d("mrpt_openni2_bookshelf", &cloud);
    let archive =
        std::fs::read(testdata::root().join("rgbd/mrpt_openni2_bookshelf/mrpt_embedded_points_xyz.npz"))
            .unwrap();
    let (shape, mrpt) = npy::read_f32(&npz::first_member(&archive));
    assert_eq!(shape, [cloud.len(), 3], "MRPT has as many points");
    // MRPT axes: X = z, Y = -x, Z = -y (intrinsics.json).
    let worst = cloud
        .positions
        .iter()
        .zip(mrpt.chunks_exact(3))
        .map(|(p, m)| {
            (p[2] - m[0])
                .abs()
                .max((p[0] + m[1]).abs())
                .max((p[1] + m[2]).abs())
        })
        .fold(0.0f32, f32::max);
    assert!(worst <= 1e-5, "worst difference from MRPT's cloud {worst} m");
}

#[test]
fn middlebury_cloud_matches_open3d() {
    assert_like_open3d(
        "middlebury2014_motorcycle_q",
        &cloud_of("middlebury2014_motorcycle_q"),
    );
}
