//! `cobotsense track`: CAMShift person tracking on a Y4M clip -> CSV with the columns of the cv2
//! reference track (`tests/data/camshift/vtest_f030_camshift_cv4.csv`), numbers printed as it
//! prints them (`%.6f`), so the two files can be compared line by line.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use clap::Args;
use cobotsense_core::vision::y4m::Y4m;
use cobotsense_core::vision::{HsvMask, Rect, TermCriteria, TrackStep, Tracker, TrackerConfig};

use super::csv::CsvWriter;

#[derive(Debug, Args)]
pub struct TrackArgs {
    /// Input clip: YUV4MPEG2, 8-bit 4:2:0 (`C420jpeg` etc.).
    #[arg(long, value_name = "FILE")]
    pub y4m: PathBuf,
    /// Start window `X,Y,W,H` in pixels (e.g. the person detector's box); its hues are the target's.
    #[arg(long, value_name = "X,Y,W,H", value_parser = parse_window)]
    pub window: Rect,
    /// First frame to track, counted from 0 at the start of the file; the histogram is taken from it.
    #[arg(long, default_value_t = 0)]
    pub start: usize,
    /// How many frames to track [default: to the end of the clip].
    #[arg(long)]
    pub frames: Option<usize>,
    /// Hue histogram bins over 0..180.
    #[arg(long, default_value_t = 16)]
    pub bins: usize,
    /// Mask: minimum saturation (0..255).
    #[arg(long, default_value_t = 60)]
    pub smin: u8,
    /// Mask: minimum value (brightness, 0..255).
    #[arg(long, default_value_t = 32)]
    pub vmin: u8,
    /// Mask: maximum value (brightness, 0..255).
    #[arg(long, default_value_t = 255)]
    pub vmax: u8,
    /// Mean shift: at most this many steps per frame.
    #[arg(long, default_value_t = 10)]
    pub max_iter: u32,
    /// Mean shift: stop once a step moves the window less than this, px.
    #[arg(long, default_value_t = 1.0)]
    pub eps: f64,
    /// Output CSV: frame,cx,cy,w,h,angle,box_x,box_y,box_w,box_h,prob_sum_in_box (rect fields empty where
    /// the track found no mass).
    #[arg(long, value_name = "OUT.csv")]
    pub csv: PathBuf,
}

pub const HEADER: &str = "frame,cx,cy,w,h,angle,box_x,box_y,box_w,box_h,prob_sum_in_box";

/// Reads the Y4M clip at `path` and hands it to `work`.
pub fn with_clip<T>(path: &Path, work: impl FnOnce(&Y4m<'_>) -> Result<T>) -> Result<T> {
    let bytes = std::fs::read(path).with_context(|| format!("cannot read {}", path.display()))?;
    let clip = Y4m::parse(&bytes).with_context(|| format!("{} is not a clip we can read", path.display()))?;
    work(&clip)
}

pub fn run(args: &TrackArgs) -> Result<()> {
    with_clip(&args.y4m, |clip| track(args, clip))
}

fn track(args: &TrackArgs, clip: &Y4m<'_>) -> Result<()> {
    let frames = clip.frames();
    let Some(first) = frames.get(args.start) else {
        bail!(
            "--start {} but {} has {} frames",
            args.start,
            args.y4m.display(),
            frames.len()
        );
    };
    let end = match args.frames {
        None => frames.len(),
        Some(n) if args.start + n <= frames.len() => args.start + n,
        Some(n) => bail!(
            "--frames {n} from --start {} runs past the clip's {} frames",
            args.start,
            frames.len()
        ),
    };
    let config = TrackerConfig {
        bins: args.bins,
        mask: HsvMask::new(args.smin, args.vmin, args.vmax)?,
        criteria: TermCriteria::new(Some(args.max_iter), Some(args.eps))?,
        ..TrackerConfig::default()
    };
    let mut tracker = Tracker::start(first, args.window, config).context("cannot start the track")?;
    let mut out = CsvWriter::create(&args.csv, HEADER)?;
    let mut lost = 0;
    for (index, frame) in frames.iter().enumerate().take(end).skip(args.start) {
        let step = tracker.step(frame).with_context(|| format!("frame {index}"))?;
        lost += usize::from(step.lost);
        out.row(&row(index, &step))?;
    }
    out.finish()?;
    eprintln!(
        "{}: tracked frames {}..{end}, {lost} flagged lost; wrote {}",
        args.y4m.display(),
        args.start,
        args.csv.display()
    );
    Ok(())
}

fn row(index: usize, step: &TrackStep) -> Vec<String> {
    let rect = step.shift.rect();
    let fixed = |value: Option<f32>| value.map(|v| format!("{v:.6}")).unwrap_or_default();
    let window = step.shift.window();
    vec![
        index.to_string(),
        fixed(rect.map(|r| r.center_x)),
        fixed(rect.map(|r| r.center_y)),
        fixed(rect.map(|r| r.width)),
        fixed(rect.map(|r| r.height)),
        fixed(rect.map(|r| r.angle_deg)),
        window.x.to_string(),
        window.y.to_string(),
        window.width.to_string(),
        window.height.to_string(),
        step.mass.to_string(),
    ]
}

fn parse_window(text: &str) -> Result<Rect, String> {
    let numbers: Vec<i32> = text
        .split(',')
        .map(|part| {
            part.trim()
                .parse()
                .map_err(|_| format!("{part:?} is not a whole number"))
        })
        .collect::<Result<_, _>>()?;
    let [x, y, width, height] = numbers[..] else {
        return Err(format!("expected X,Y,W,H (4 numbers), got {}", numbers.len()));
    };
    if width <= 0 || height <= 0 {
        return Err(format!("width and height must be positive, got {width}x{height}"));
    }
    Ok(Rect::new(x, y, width, height))
}
