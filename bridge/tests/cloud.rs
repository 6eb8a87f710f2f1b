//! `cobotsense cloud` on the real RGB-D frame and in seed 004's pseudo-depth mode: binary PLY with the fixed
//! header, Open3D's point count and first point, colours from the colour image; clear errors.
#![cfg(test)]

use std::path::Path;
use std::process::{Command, Output};

#[path = "../../tests/support/testdata.rs"]
mod testdata;

fn cobotsense(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_cobotsense"))
        .args(args)
        .env_remove("RUST_BACKTRACE")
        .output()
        .unwrap()
}

/// (vertex count, body) of a binary PLY.
fn ply(path: &Path) -> (usize, Vec<u8>) {
    let bytes = std::fs::read(path).unwrap();
    let end = b"end_header\n";
    let at = bytes.windows(end.len()).position(|w| w == end).unwrap() + end.len();
    let header = std::str::from_utf8(&bytes[..at]).unwrap();
    assert!(
        header.starts_with("ply\nformat binary_little_endian 1.0\n"),
        "{header}"
    );
    let count = header
        .lines()
        .find_map(|l| l.strip_prefix("element vertex "))
        .unwrap()
        .parse()
        .unwrap();
    (count, bytes[at..].to_vec())
}

#[test]
fn depth_png_to_ply_like_open3d_and_pseudo_depth_has_a_point_per_pixel() {
    let dir = std::env::temp_dir().join(format!("cobotsense-cloud-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let frame = testdata::root().join("rgbd/mrpt_openni2_bookshelf");
    let out = dir.join("bookshelf.ply");
    let run = cobotsense(&[
        "cloud",
        "--depth",
        frame.join("depth_mm.png").to_str().unwrap(),
        "--intrinsics",
        frame.join("intrinsics.json").to_str().unwrap(),
        "--color",
        frame.join("color.png").to_str().unwrap(),
        "--ply",
        out.to_str().unwrap(),
    ]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let (count, body) = ply(&out);
    assert_eq!(count, 273_225, "Open3D's count");
    assert_eq!(body.len(), count * 15);
    let x = f32::from_le_bytes(body[0..4].try_into().unwrap());
    let z = f32::from_le_bytes(body[8..12].try_into().unwrap());
    assert!(
        (f64::from(x) + 1.3032716248591323).abs() < 1e-6 && (z - 2.56).abs() < 1e-6,
        "{x} {z}"
    );
    assert_ne!(&body[12..15], &[255, 255, 255], "coloured from color.png");

    let photo = testdata::root().join("images/skimage_astronaut.png");
    let pseudo = dir.join("pseudo.ply");
    let run = cobotsense(&[
        "cloud",
        "--pseudo",
        photo.to_str().unwrap(),
        "--ply",
        pseudo.to_str().unwrap(),
    ]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    assert_eq!(ply(&pseudo).0, 512 * 512);

    let wrong = cobotsense(&[
        "cloud",
        "--depth",
        frame.join("color.png").to_str().unwrap(),
        "--intrinsics",
        frame.join("intrinsics.json").to_str().unwrap(),
        "--ply",
        dir.join("x.ply").to_str().unwrap(),
    ]);
    assert!(String::from_utf8_lossy(&wrong.stderr).contains("not a 16-bit grayscale depth image"));
    std::fs::remove_dir_all(dir).unwrap();
}
