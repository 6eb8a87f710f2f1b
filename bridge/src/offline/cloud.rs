//! `cobotsense cloud`: a depth image (16-bit PNG, `--intrinsics` JSON) or, with `--pseudo`, any photo as
//! seed 004's gray-level pseudo-depth, to a binary PLY point cloud, coloured by `--color` (same size as the
//! depth image) or by the photo itself.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Context, Result, bail};
use clap::Args;
use cobotsense_core::cloud::{
    ColorFrameDyn, DepthPng, Intrinsics, PointCloud, from_depth, pseudo_depth, to_ply, voxel_downsample,
};

use super::image_file::read_image;

#[derive(Debug, Args)]
pub struct CloudArgs {
    /// Depth image: 16-bit grayscale PNG, `depth_scale` units per metre (default mm), 0 = no depth.
    #[arg(
        long,
        value_name = "PNG",
        conflicts_with = "pseudo",
        required_unless_present = "pseudo"
    )]
    pub depth: Option<PathBuf>,
    /// Camera intrinsics JSON: {"width","height","fx","fy","cx","cy","depth_scale","depth_trunc_m"} (or
    /// those inside a "depth" object).
    #[arg(long, value_name = "JSON", required_unless_present = "pseudo")]
    pub intrinsics: Option<PathBuf>,
    /// Seed 004's mode: the gray level of this photo as depth (fx = fy = 500, centre w/2, h/2).
    #[arg(long, value_name = "IMAGE")]
    pub pseudo: Option<PathBuf>,
    /// Colour image registered to the depth image (same size) [default: white points].
    #[arg(long, value_name = "IMAGE", conflicts_with = "pseudo")]
    pub color: Option<PathBuf>,
    /// Use every N-th pixel in both directions.
    #[arg(long, default_value_t = 1)]
    pub stride: usize,
    /// Then keep one point per voxel of this size, m (mean position and colour).
    #[arg(long, value_name = "M")]
    pub voxel: Option<f32>,
    /// Output: binary little-endian PLY (x y z float, red green blue uchar).
    #[arg(long, value_name = "OUT.ply")]
    pub ply: PathBuf,
}

pub fn run(args: &CloudArgs) -> Result<()> {
    let mut cloud = PointCloud::default();
    let started;
    if let Some(photo) = &args.pseudo {
        let photo = read_image(photo)?;
        let frame = photo.frame()?;
        started = Instant::now();
        pseudo_depth(&frame, args.stride, &mut cloud)?;
    } else {
        let (Some(depth_path), Some(intrinsics_path)) = (&args.depth, &args.intrinsics) else {
            bail!("give --depth PNG and --intrinsics JSON, or --pseudo IMAGE");
        };
        let text = std::fs::read_to_string(intrinsics_path)
            .with_context(|| format!("cannot read {}", intrinsics_path.display()))?;
        let intrinsics =
            Intrinsics::from_json(&text).with_context(|| intrinsics_path.display().to_string())?;
        let bytes =
            std::fs::read(depth_path).with_context(|| format!("cannot read {}", depth_path.display()))?;
        let depth = DepthPng::decode(&bytes).with_context(|| depth_path.display().to_string())?;
        let image = depth.image();
        let color = args.color.as_deref().map(read_image).transpose()?;
        let frame = color.as_ref().map(|photo| photo.frame()).transpose()?;
        started = Instant::now();
        from_depth(
            &image,
            &intrinsics,
            frame.as_ref().map(|f| f as &dyn ColorFrameDyn),
            args.stride,
            &mut cloud,
        )
        .with_context(|| depth_path.display().to_string())?;
    }
    if let Some(size) = args.voxel {
        let mut reduced = PointCloud::default();
        voxel_downsample(&cloud, size, &mut reduced)?;
        cloud = reduced;
    }
    let ms = started.elapsed().as_secs_f64() * 1e3;
    std::fs::write(&args.ply, to_ply(&cloud))
        .with_context(|| format!("cannot write {}", args.ply.display()))?;
    match cloud.bounds() {
        Some((lo, hi)) => eprintln!(
            "cobotsense cloud: {} points in {ms:.1} ms, x {:.3}..{:.3} y {:.3}..{:.3} z {:.3}..{:.3} m -> {}",
            cloud.len(),
            lo[0],
            hi[0],
            lo[1],
            hi[1],
            lo[2],
            hi[2],
            args.ply.display()
        ),
        None => eprintln!(
            "cobotsense cloud: no valid depth, empty cloud -> {}",
            args.ply.display()
        ),
    }
    Ok(())
}
