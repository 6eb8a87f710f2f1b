//! `cobotsense experiment tracking-table` (seed 002 Table 1) on the real clip (`tests/data/`) with the
//! real person detector (`public/models`): the seed's columns, one run per person found at the start, each
//! over the rest of the clip; accuracy against the detector's people and against a `--reference` CSV
//! (cv2's track of one person; boxes where nobody is; the whole frame); clear errors for bad input.
#![cfg(test)]

use std::path::Path;
use std::process::{Command, Output};

#[path = "../../tests/support/scratch.rs"]
mod scratch;
#[path = "../../tests/support/testdata.rs"]
mod testdata;

const CLIP: &str = "video/vtest_f030-129_640x480.y4m";
const CLIP_FRAMES: usize = 100;
/// cv2's CamShift track of the person in the light shirt, from frame 0 (`tests/data/camshift/`).
const CV2_TRACK: &str = "camshift/vtest_f030_camshift_cv4.csv";
const HEADER: &str = "run,frames,ms_per_frame,fps,window_w_px,window_h_px,accuracy_pct";

/// Runs `cobotsense` in the repository root, so the default `public/models` is found.
fn cobotsense(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_cobotsense"))
        .args(args)
        .current_dir(Path::new(env!("CARGO_MANIFEST_DIR")).join(".."))
        .env_remove("COBOTSENSE_MODELS")
        .output()
        .unwrap()
}

/// One table row's numbers.
#[derive(Debug)]
struct Row {
    run: usize,
    frames: usize,
    ms: f64,
    fps: f64,
    window: (u32, u32),
    accuracy_pct: f64,
}

/// Runs the experiment with `extra` flags; its rows and summary.
fn tracking_table(name: &str, extra: &[&str]) -> (Vec<Row>, String) {
    let out = scratch::dir("tracking", name);
    let clip = testdata::path(CLIP);
    let mut args = vec![
        "experiment",
        "tracking-table",
        "--y4m",
        clip.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend(extra);
    let output = cobotsense(&args);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let csv = std::fs::read_to_string(out.join("tracking-table.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some(HEADER));
    let rows = lines
        .map(|line| {
            let f: Vec<&str> = line.split(',').collect();
            assert_eq!(f.len(), 7, "{line}");
            Row {
                run: f[0].parse().unwrap(),
                frames: f[1].parse().unwrap(),
                ms: f[2].parse().unwrap(),
                fps: f[3].parse().unwrap(),
                window: (f[4].parse().unwrap(), f[5].parse().unwrap()),
                accuracy_pct: f[6].parse().unwrap(),
            }
        })
        .collect();
    let summary = std::fs::read_to_string(out.join("tracking-table.summary.txt")).unwrap();
    let svg = std::fs::read_to_string(out.join("tracking-table.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("seed"), "{svg}");
    (rows, summary)
}

#[test]
fn one_run_per_person_found_at_the_start_over_the_whole_clip() {
    let (rows, summary) = tracking_table("detector", &[]);
    println!("{summary}");
    for row in &rows {
        println!("{row:?}");
    }
    // One run per person the detector found in frame 0 (the summary says how many), at most 5.
    let found: usize = summary
        .split("the detector found ")
        .nth(1)
        .and_then(|rest| rest.split(' ').next())
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("{summary}"));
    assert!(found >= 1, "{summary}");
    assert_eq!(rows.len(), found.min(5), "{summary}");
    assert_eq!(
        rows.iter().map(|r| r.run).collect::<Vec<_>>(),
        (1..=rows.len()).collect::<Vec<_>>()
    );
    for row in &rows {
        assert_eq!(row.frames, CLIP_FRAMES, "{row:?}: every run covers the clip");
        assert!(row.ms > 0.0 && row.ms < 100.0, "{row:?}");
        // FPS = 1000 / ms, ms rounded to 3 decimals in the CSV.
        assert!(
            (row.fps - 1e3 / row.ms).abs() <= 0.05 + 1e3 * 0.0005 / (row.ms * row.ms),
            "{row:?}"
        );
        assert!(
            row.window.0 > 0 && row.window.1 > 0 && row.window.0 <= 640 && row.window.1 <= 480,
            "{row:?}"
        );
        // The two walkers of this clip stay tracked and detected: the track is on one of them.
        assert!(row.accuracy_pct >= 80.0, "{row:?}");
    }
    let frames: usize = rows.iter().map(|r| r.frames).sum();
    assert!(
        summary.starts_with(&format!("tracking-table: {} runs, {frames} frames: ", rows.len())),
        "{summary}"
    );
    assert!(summary.contains("runs from frame 0"), "{summary}");
    assert!(
        summary.contains("against the detector's people in each frame"),
        "{summary}"
    );

    // --runs caps the runs (most confident first: the same first run).
    let (one, _) = tracking_table("one", &["--runs", "1"]);
    assert_eq!(one.len(), 1);
    assert_eq!(one[0].window, rows[0].window);
    assert_eq!(one[0].accuracy_pct, rows[0].accuracy_pct);
}

#[test]
fn a_reference_csv_gives_the_accuracy_against_its_boxes() {
    // cv2's track of the walker in the red jacket: the most confident detection, run 1, is on them.
    let reference = testdata::path(CV2_TRACK);
    let (rows, summary) = tracking_table("cv2", &["--reference", reference.to_str().unwrap()]);
    for row in &rows {
        println!("{row:?}");
    }
    assert!(
        summary.contains(CV2_TRACK.rsplit('/').next().unwrap()),
        "{summary}"
    );
    assert!(rows[0].accuracy_pct >= 90.0, "{rows:?}");

    // Boxes nobody is in: 0 %. Several boxes in a frame, any counts.
    let dir = scratch::dir("tracking", "own");
    let nowhere = dir.join("nowhere.csv");
    let mut text = String::from("frame,box_x,box_y,box_w,box_h\n");
    for frame in 0..CLIP_FRAMES {
        text.push_str(&format!("{frame},0,0,2,2\n{frame},638,478,2,2\n"));
    }
    std::fs::write(&nowhere, &text).unwrap();
    let (rows, _) = tracking_table("nowhere", &["--reference", nowhere.to_str().unwrap()]);
    assert!(rows.iter().all(|r| r.accuracy_pct == 0.0), "{rows:?}");
    let everywhere = dir.join("everywhere.csv");
    let mut text = String::from("box_w,box_h,frame,box_x,box_y\n");
    for frame in 0..CLIP_FRAMES {
        text.push_str(&format!("2,2,{frame},0,0\n640,480,{frame},0,0\n"));
    }
    std::fs::write(&everywhere, &text).unwrap();
    let (rows, _) = tracking_table("everywhere", &["--reference", everywhere.to_str().unwrap()]);
    // The whole frame: every frame whose track is not flagged lost.
    assert!(rows.iter().all(|r| r.accuracy_pct >= 50.0), "{rows:?}");
}

#[test]
fn bad_input_is_a_clear_error() {
    let dir = scratch::dir("tracking", "bad");
    let out = dir.join("out");
    let out = out.to_str().unwrap();
    let clip = testdata::path(CLIP);
    let clip = clip.to_str().unwrap();
    let fails = |args: &[&str]| {
        let output = cobotsense(args);
        assert!(!output.status.success(), "{args:?} succeeded");
        String::from_utf8_lossy(&output.stderr).into_owned()
    };
    let base = ["experiment", "tracking-table", "--out", out];
    assert!(fails(&base).contains("needs --y4m FILE"));
    fn joined<'a>(parts: &[&[&'a str]]) -> Vec<&'a str> {
        parts.concat()
    }
    let with = |extra: &[&'static str]| joined(&[&base, &["--y4m", clip], extra]);
    assert!(fails(&with(&["--runs", "0"])).contains("--runs must be at least 1"));
    assert!(fails(&with(&["--models", "/nonexistent"])).contains("--models /nonexistent: not a folder"));
    let write = |name: &str, text: &str| {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        path.to_str().unwrap().to_owned()
    };
    let past = write("past.csv", "frame,box_x,box_y,box_w,box_h\n100,1,2,3,4\n");
    assert!(fails(&joined(&[&base, &["--y4m", clip, "--reference", &past]])).contains("names frame 100 but"));
    let bad = write("bad.csv", "frame,box_x,box_y,box_w,box_h\n0,1,2,three,4\n");
    let error = fails(&joined(&[&base, &["--y4m", clip, "--reference", &bad]]));
    assert!(
        error.contains("reference line 2: box_w \"three\" is not a number"),
        "{error}"
    );
    let not_a_clip = write("clip.y4m", "not a clip");
    let error = fails(&joined(&[&base, &["--y4m", &not_a_clip]]));
    assert!(error.contains("is not a clip we can read"), "{error}");
    assert!(!Path::new(out).join("tracking-table.csv").exists());
}
