//! `cobotsense track` against cv2: the real clip (`tests/data/`) tracked by the real CLI, frame
//! by frame against `cv2.CamShift`'s track; and the crop embedded in the wasm test, checked to be the
//! clip's pixels and to give the same track.
#![cfg(test)]

use std::path::{Path, PathBuf};
use std::process::Command;

use cobotsense_core::vision::y4m::Y4m;

#[path = "../../tests/support/scratch.rs"]
mod scratch;
#[path = "../../tests/support/testdata.rs"]
mod testdata;

const CLIP: &str = "video/vtest_f030-129_640x480.y4m";
const REFERENCE: &str = "camshift/vtest_f030_camshift_cv4.csv";
/// The wasm test's fixture (`core/tests/vision_browser.rs`) and where it was cut from.
const CROP: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../core/tests/fixtures/vtest_f030-034_crop488x184.y4m"
);
const CROP_RECT: (usize, usize, usize, usize) = (488, 184, 152, 152);
const CROP_FRAMES: usize = 5;

/// The real clip and cv2's track of it (`tests/data/`).
fn reference_clip() -> (PathBuf, String) {
    (testdata::path(CLIP), testdata::read_string(REFERENCE))
}

fn track(y4m: &Path, window: &str, out: &Path, extra: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_cobotsense"))
        .args([
            "track",
            "--y4m",
            y4m.to_str().unwrap(),
            "--window",
            window,
            "--csv",
            out.to_str().unwrap(),
        ])
        .args(extra)
        .output()
        .unwrap()
}

/// One CSV row: frame, rotated rect (cx, cy, w, h, angle), window (x, y, w, h), back-projection sum.
#[derive(Debug, Clone, PartialEq)]
struct Row {
    text: String,
    center: (f64, f64),
    window: (i64, i64, i64, i64),
}

fn rows(csv: &str) -> Vec<Row> {
    csv.lines()
        .skip(1)
        .map(|line| {
            let f: Vec<&str> = line.split(',').collect();
            let n = |i: usize| f[i].parse::<f64>().unwrap();
            let w = |i: usize| f[i].parse::<i64>().unwrap();
            Row {
                text: line.to_owned(),
                center: (n(1), n(2)),
                window: (w(6), w(7), w(8), w(9)),
            }
        })
        .collect()
}

fn iou(a: (i64, i64, i64, i64), b: (i64, i64, i64, i64)) -> f64 {
    let w = (a.0 + a.2).min(b.0 + b.2) - a.0.max(b.0);
    let h = (a.1 + a.3).min(b.1 + b.3) - a.1.max(b.1);
    let common = (w.max(0) * h.max(0)) as f64;
    common / ((a.2 * a.3 + b.2 * b.3) as f64 - common)
}

#[test]
fn track_matches_cv2_frame_by_frame() {
    let (clip, reference) = reference_clip();
    let dir = scratch::dir("track", "clip");
    let out = dir.join("track.csv");
    let output = track(&clip, "512,199,55,111", &out, &[]);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let csv = std::fs::read_to_string(&out).unwrap();
    assert_eq!(csv.lines().next(), reference.lines().next(), "header");
    let (ours, theirs) = (rows(&csv), rows(&reference));
    assert_eq!(ours.len(), theirs.len());
    let ious: Vec<f64> = ours
        .iter()
        .zip(&theirs)
        .map(|(a, b)| iou(a.window, b.window))
        .collect();
    let mut centre_px: Vec<f64> = ours
        .iter()
        .zip(&theirs)
        .map(|(a, b)| (a.center.0 - b.center.0).hypot(a.center.1 - b.center.1))
        .collect();
    centre_px.sort_by(f64::total_cmp);
    let exact = ours.iter().zip(&theirs).filter(|(a, b)| a.text == b.text).count();
    let good = ious.iter().filter(|&&v| v >= 0.95).count();
    let min_iou = ious.iter().copied().fold(f64::INFINITY, f64::min);
    let median = centre_px[centre_px.len() / 2];
    println!(
        "{exact}/{} rows identical to cv2's; window IoU >= 0.95 on {good}, min {min_iou:.3}; centre error \
         median {median:.3} px, max {:.3} px",
        ours.len(),
        centre_px[centre_px.len() - 1]
    );
    assert!(
        good * 100 >= 95 * ours.len(),
        "IoU >= 0.95 on only {good} of {} frames",
        ours.len()
    );
    assert!(median <= 1.5, "median centre error {median} px");
}

/// Columns `x..x + w`, rows `y..y + h` of each I420 frame (x, y, w, h even), as a Y4M clip.
fn crop(clip: &Y4m, (x, y, w, h): (usize, usize, usize, usize), frames: usize) -> Vec<u8> {
    let mut out = format!("YUV4MPEG2 W{w} H{h} F10:1 Ip A0:0 C420jpeg\n").into_bytes();
    let width = clip.width();
    for frame in &clip.frames()[..frames] {
        out.extend_from_slice(b"FRAME\n");
        let [luma, u, v] = frame.planes();
        for row in y..y + h {
            out.extend_from_slice(&luma[row * width + x..][..w]);
        }
        for plane in [u, v] {
            for row in y / 2..(y + h) / 2 {
                out.extend_from_slice(&plane[row * width / 2 + x / 2..][..w / 2]);
            }
        }
    }
    out
}

#[test]
fn browser_fixture_is_a_crop_of_the_clip_with_the_same_track() {
    let (clip, reference) = reference_clip();
    let bytes = std::fs::read(&clip).unwrap();
    let cut = crop(&Y4m::parse(&bytes).unwrap(), CROP_RECT, CROP_FRAMES);
    if std::env::var_os("COBOTSENSE_WRITE_FIXTURES").is_some() {
        std::fs::write(CROP, &cut).unwrap();
    }
    assert!(
        std::fs::read(CROP).unwrap() == cut,
        "{CROP} is not the crop (COBOTSENSE_WRITE_FIXTURES=1 rewrites it)"
    );
    let dir = scratch::dir("track", "crop");
    let out = dir.join("track.csv");
    let (x0, y0, ..) = CROP_RECT;
    let window = format!("{},{},55,111", 512 - x0, 199 - y0);
    let output = track(Path::new(CROP), &window, &out, &[]);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let ours = rows(&std::fs::read_to_string(&out).unwrap());
    for (a, b) in ours.iter().zip(rows(&reference)) {
        let (x0, y0) = (x0 as f64, y0 as f64);
        assert_eq!(
            (a.center.0 + x0, a.center.1 + y0),
            b.center,
            "{} vs {}",
            a.text,
            b.text
        );
        let (x, y, w, h) = a.window;
        assert_eq!(
            (x + x0 as i64, y + y0 as i64, w, h),
            b.window,
            "{} vs {}",
            a.text,
            b.text
        );
        assert_eq!(
            a.text.split(',').skip(3).take(3).collect::<Vec<_>>(),
            b.text.split(',').skip(3).take(3).collect::<Vec<_>>()
        );
        assert_eq!(a.text.rsplit(',').next(), b.text.rsplit(',').next());
    }
    assert_eq!(ours.len(), CROP_FRAMES);
}

#[test]
fn start_and_frames_select_a_span() {
    let (clip, reference) = reference_clip();
    let dir = scratch::dir("track", "span");
    let out = dir.join("track.csv");
    // Start at frame 0 but stop after 3: the first rows of the reference, frame numbers from the file.
    let output = track(&clip, "512,199,55,111", &out, &["--frames", "3"]);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let csv = std::fs::read_to_string(&out).unwrap();
    assert_eq!(
        csv.lines().collect::<Vec<_>>(),
        reference.lines().take(4).collect::<Vec<_>>()
    );
    let output = track(&clip, "480,195,30,71", &out, &["--start", "9", "--frames", "2"]);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let frames: Vec<String> = rows(&std::fs::read_to_string(&out).unwrap())
        .iter()
        .map(|r| r.text.split(',').next().unwrap().to_owned())
        .collect();
    assert_eq!(frames, ["9", "10"]);
}

#[test]
fn bad_input_is_a_clear_error() {
    let dir = scratch::dir("track", "errors");
    let out = dir.join("track.csv");
    let not_y4m = dir.join("not.y4m");
    std::fs::write(&not_y4m, "RIFF....").unwrap();
    let truncated = dir.join("short.y4m");
    std::fs::write(&truncated, b"YUV4MPEG2 W4 H2 F10:1\nFRAME\n\x10\x10").unwrap();
    let cases: [(&Path, &str, &[&str], &str); 5] = [
        (&not_y4m, "0,0,2,2", &[], "not a Y4M file"),
        (&truncated, "0,0,2,2", &[], "frame 0 is truncated: 2 of 12 bytes"),
        (&not_y4m, "0,0,2", &[], "expected X,Y,W,H (4 numbers), got 3"),
        (&not_y4m, "0,0,0,5", &[], "width and height must be positive"),
        (&dir.join("missing.y4m"), "0,0,2,2", &[], "cannot read"),
    ];
    for (path, window, extra, message) in cases {
        let output = track(path, window, &out, extra);
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(
            !output.status.success() && stderr.contains(message),
            "{window}: {stderr}"
        );
    }
    let empty = dir.join("empty.y4m");
    std::fs::write(&empty, b"YUV4MPEG2 W4 H2\n").unwrap();
    let output = track(&empty, "0,0,2,2", &out, &[]);
    assert!(
        String::from_utf8_lossy(&output.stderr).contains("--start 0 but"),
        "{output:?}"
    );
    let one = dir.join("one.y4m");
    std::fs::write(&one, [b"YUV4MPEG2 W4 H2\nFRAME\n".as_slice(), &[16; 12]].concat()).unwrap();
    let output = track(&one, "10,10,2,2", &out, &[]);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("lies outside the 4x2 frame"), "{stderr}");
    let output = track(&one, "0,0,2,2", &out, &["--frames", "2"]);
    assert!(
        String::from_utf8_lossy(&output.stderr).contains("runs past the clip's 1 frames"),
        "{output:?}"
    );
}
