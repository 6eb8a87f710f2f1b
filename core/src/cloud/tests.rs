// Clippy counts a module as test code by a `cfg(test)` on the module itself (`clippy.toml`).
#![cfg(test)]
use super::*;
use crate::vision::{PackedFrame, PixelFormat};

#[test]
fn pinhole_points_follow_the_formula_and_skip_invalid_depths() {
    let intrinsics = Intrinsics {
        width: 3,
        height: 2,
        fx: 2.0,
        fy: 4.0,
        cx: 1.0,
        cy: 0.5,
        depth_scale: 1000.0,
        depth_trunc_m: 5.0,
    };
    let values = [1000, 0, 2000, 6000, 500, 4999];
    let depth = DepthImage {
        width: 3,
        height: 2,
        values: &values,
    };
    let mut cloud = PointCloud::default();
    from_depth(&depth, &intrinsics, None, 1, &mut cloud).unwrap();
    // (u, v, z): (0,0,1), (2,0,2), (1,1,0.5), (2,1,4.999); 0 and 6 m (>= trunc) are dropped.
    assert_eq!(cloud.len(), 4);
    assert_eq!(cloud.positions[0], [-0.5, -0.125, 1.0]);
    assert_eq!(cloud.positions[1], [1.0, -0.25, 2.0]);
    assert_eq!(cloud.positions[2], [0.0, 0.0625, 0.5]);
    assert_eq!(cloud.colors[0], [255, 255, 255]);
    from_depth(&depth, &intrinsics, None, 2, &mut cloud).unwrap();
    assert_eq!(cloud.positions, [[-0.5, -0.125, 1.0], [1.0, -0.25, 2.0]]);
}

#[test]
fn colours_come_from_the_frame_and_sizes_must_match() {
    let intrinsics = Intrinsics::seed_004(2, 1);
    let rgb = [10, 20, 30, 200, 100, 50];
    let frame = PackedFrame::new(2, 1, PixelFormat::Rgb, &rgb).unwrap();
    let mut cloud = PointCloud::default();
    let intr = pseudo_depth(&frame, 1, &mut cloud).unwrap();
    assert_eq!((intr.cx, intr.cy, intr.fx), (1.0, 0.0, 500.0));
    assert_eq!(cloud.colors, [[10, 20, 30], [200, 100, 50]]);
    let gray = f32::from(gray_of(10, 20, 30)) / 255.0;
    assert!((cloud.positions[0][2] - gray).abs() < 1e-7);
    assert!((cloud.positions[0][0] - (-gray / 500.0)).abs() < 1e-9);
    let values = [1000u16; 4];
    let depth = DepthImage {
        width: 4,
        height: 1,
        values: &values,
    };
    let error = from_depth(&depth, &intrinsics, None, 1, &mut cloud).unwrap_err();
    assert!(matches!(error, CloudError::Size { .. }), "{error}");
    assert_eq!(
        from_depth(&depth, &Intrinsics::seed_004(4, 1), None, 0, &mut cloud),
        Err(CloudError::Stride)
    );
}

#[test]
fn gray_is_opencvs() {
    // cv2.cvtColor(np.uint8([[[b, g, r]]]), cv2.COLOR_BGR2GRAY) for a few colours.
    assert_eq!(gray_of(255, 255, 255), 255);
    assert_eq!(gray_of(255, 0, 0), 76);
    assert_eq!(gray_of(0, 255, 0), 150);
    assert_eq!(gray_of(0, 0, 255), 29);
}

#[test]
fn voxels_average_their_points_and_ply_has_the_fixed_header() {
    let cloud = PointCloud {
        positions: vec![[0.01, 0.01, 0.01], [0.03, 0.01, 0.01], [0.5, 0.5, 0.5]],
        colors: vec![[0, 0, 0], [100, 200, 50], [1, 2, 3]],
    };
    let mut out = PointCloud::default();
    voxel_downsample(&cloud, 0.1, &mut out).unwrap();
    assert_eq!(out.len(), 2);
    assert!((out.positions[0][0] - 0.02).abs() < 1e-7);
    assert_eq!(out.colors[0], [50, 100, 25]);
    assert!(voxel_downsample(&cloud, 0.0, &mut out).is_err());
    let ply = to_ply(&cloud);
    let header_end = b"end_header\n";
    let at = ply
        .windows(header_end.len())
        .position(|w| w == header_end)
        .unwrap()
        + header_end.len();
    let header = std::str::from_utf8(&ply[..at]).unwrap();
    assert!(header.contains("format binary_little_endian 1.0\n"));
    assert!(header.contains("element vertex 3\n"));
    assert!(header.contains("property float x\n") && header.contains("property uchar blue\n"));
    assert_eq!(ply.len() - at, 3 * 15);
    assert_eq!(&ply[at..at + 4], &0.01f32.to_le_bytes());
}

fn encode_png(width: u32, height: u32, color: png::ColorType, depth: png::BitDepth, data: &[u8]) -> Vec<u8> {
    let mut bytes = Vec::new();
    let mut encoder = png::Encoder::new(&mut bytes, width, height);
    encoder.set_color(color);
    encoder.set_depth(depth);
    let mut writer = encoder.write_header().unwrap();
    writer.write_image_data(data).unwrap();
    writer.finish().unwrap();
    bytes
}

#[test]
fn depth_pngs_decode_to_their_16_bit_values_and_others_are_refused() {
    let values: [u16; 6] = [0, 1, 1000, 4095, 65535, 257];
    let data: Vec<u8> = values.iter().flat_map(|v| v.to_be_bytes()).collect();
    let bytes = encode_png(3, 2, png::ColorType::Grayscale, png::BitDepth::Sixteen, &data);
    let depth = DepthPng::decode(&bytes).unwrap();
    assert_eq!((depth.width, depth.height), (3, 2));
    assert_eq!(depth.values, values);
    assert_eq!(depth.image().values.len(), 6);
    let rgb = encode_png(2, 1, png::ColorType::Rgb, png::BitDepth::Eight, &[0; 6]);
    let error = DepthPng::decode(&rgb).unwrap_err().to_string();
    assert!(error.contains("16-bit grayscale"), "{error}");
    assert!(DepthPng::decode(b"not a png").is_err());
}
