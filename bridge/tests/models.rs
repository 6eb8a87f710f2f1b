//! `cobotsense classify` and `detect` on the reference photos: JSON Lines in the documented shape, the
//! same top-1 class and person boxes as onnxruntime (`tests/data/refs/models/`), the OIDv4 model
//! by `--model`, and clear errors for a missing card or a model of the wrong kind.
#![cfg(test)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

#[path = "../../tests/support/testdata.rs"]
mod testdata;

fn image(name: &str) -> String {
    testdata::path(&format!("images/{name}")).display().to_string()
}

fn reference(stem: &str, suffix: &str) -> Value {
    serde_json::from_slice(&testdata::read(&format!("refs/models/{stem}{suffix}"))).unwrap()
}

/// Runs `cobotsense` in the repository root, so the default `public/models` is found.
fn cobotsense(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_cobotsense"))
        .args(args)
        .current_dir(root())
        .env_remove("COBOTSENSE_MODELS")
        .env_remove("RUST_BACKTRACE")
        .output()
        .unwrap()
}

fn json_lines(output: &Output) -> Vec<Value> {
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    String::from_utf8_lossy(&output.stdout)
        .lines()
        .map(|line| serde_json::from_str(line).unwrap())
        .collect()
}

fn iou(a: &Value, b: &Value) -> f64 {
    let v = |x: &Value| -> Vec<f64> {
        x.as_array()
            .unwrap()
            .iter()
            .map(|n| n.as_f64().unwrap())
            .collect()
    };
    let (a, b) = (v(a), v(b));
    let w = (a[2].min(b[2]) - a[0].max(b[0])).max(0.0);
    let h = (a[3].min(b[3]) - a[1].max(b[1])).max(0.0);
    let area = |r: &[f64]| (r[2] - r[0]) * (r[3] - r[1]);
    w * h / (area(&a) + area(&b) - w * h)
}

#[test]
fn classify_prints_one_json_line_per_image_with_the_reference_top1() {
    let stems = ["skimage_chelsea", "opencv_fruits"];
    let files = [image("skimage_chelsea.png"), image("opencv_fruits.jpg")];
    let lines = json_lines(&cobotsense(&[
        "classify", "--json", "--top", "3", &files[0], &files[1],
    ]));
    assert_eq!(lines.len(), 2);
    for ((line, file), stem) in lines.iter().zip(&files).zip(stems) {
        assert_eq!(line["image"], file.as_str());
        let top = line["top"].as_array().unwrap();
        assert_eq!(top.len(), 3);
        let expected = &reference(stem, ".json")["top5"][0];
        assert_eq!(top[0]["id"], expected["id"], "{stem}: {line}");
        assert_eq!(top[0]["label"], expected["label"]);
        let prob = top[0]["prob"].as_f64().unwrap();
        assert!(
            (prob - expected["prob"].as_f64().unwrap()).abs() < 0.02,
            "{stem}: {prob}"
        );
    }
}

#[test]
fn detect_finds_the_reference_people_and_oidv4_objects() {
    let files = [image("skimage_astronaut.png"), image("skimage_chelsea.png")];
    let lines = json_lines(&cobotsense(&["detect", "--json", &files[0], &files[1]]));
    let people = reference("skimage_astronaut", ".json")["people"].clone();
    let found = lines[0]["detections"].as_array().unwrap();
    assert_eq!(found.len(), 1, "{}", lines[0]);
    assert_eq!(found[0]["label"], "person");
    assert!(iou(&found[0]["box_xyxy_px"], &people[0]["box_xyxy_px"]) >= 0.9);
    assert_eq!(
        lines[1]["detections"],
        Value::Array(vec![]),
        "no person in the cat photo"
    );

    let oid = root()
        .join("public/models/ssd_mbv2_oidv4.json")
        .display()
        .to_string();
    let lines = json_lines(&cobotsense(&["detect", "--json", "--model", &oid, &files[1]]));
    let expected = &reference("skimage_chelsea", ".oid.json")["detections"][0];
    let found = &lines[0]["detections"][0];
    assert_eq!(found["label"], "cat");
    assert!(
        iou(&found["box_xyxy_px"], &expected["box_xyxy_px"]) >= 0.9,
        "{found}"
    );
}

#[test]
fn a_missing_card_or_a_model_of_the_wrong_kind_is_a_clear_error() {
    let dir = std::env::temp_dir().join(format!("cobotsense-models-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let onnx = dir.join("mobilenetv2.onnx");
    std::fs::write(&onnx, b"not really").unwrap();
    let output = cobotsense(&[
        "classify",
        "--model",
        onnx.to_str().unwrap(),
        &image("skimage_coffee.png"),
    ]);
    assert!(!output.status.success());
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        stderr.contains("mobilenetv2.json") && stderr.contains("model card"),
        "{stderr}"
    );

    let person = root()
        .join("public/models/person_ssdlite_mbv2.json")
        .display()
        .to_string();
    let output = cobotsense(&["classify", "--model", &person, &image("skimage_coffee.png")]);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        !output.status.success() && stderr.contains("is a detect model"),
        "{stderr}"
    );

    let output = cobotsense(&["classify", "no-such-image.png"]);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        !output.status.success() && stderr.contains("no-such-image.png"),
        "{stderr}"
    );
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn the_lighting_experiment_writes_its_table_plot_and_summary() {
    let dir = std::env::temp_dir().join(format!("cobotsense-lighting-{}", std::process::id()));
    let (photos, out) = (dir.join("photos"), dir.join("out"));
    std::fs::create_dir_all(&photos).unwrap();
    for name in ["skimage_astronaut.png", "skimage_chelsea.png"] {
        std::fs::copy(image(name), photos.join(name)).unwrap();
    }
    let output = cobotsense(&[
        "experiment",
        "lighting",
        "--images",
        photos.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let table = std::fs::read_to_string(out.join("lighting.csv")).unwrap();
    let rows: Vec<Vec<&str>> = table.lines().map(|l| l.split(',').collect()).collect();
    assert_eq!(
        rows[0],
        [
            "lux",
            "images",
            "draws",
            "top1_agreement_pct",
            "people",
            "person_recall_pct",
            "ms_per_image"
        ]
    );
    assert_eq!(rows.len(), 7, "{table}");
    let lux: Vec<&str> = rows[1..].iter().map(|r| r[0]).collect();
    assert_eq!(lux, ["100", "300", "500", "700", "1000", "1500"]);
    for row in &rows[1..] {
        let agreement: f64 = row[3].parse().unwrap();
        assert!((0.0..=100.0).contains(&agreement), "{row:?}");
        assert_eq!(row[4], "1", "one person in the two photos");
    }
    assert!(
        std::fs::read_to_string(out.join("lighting.svg"))
            .unwrap()
            .starts_with("<svg")
    );
    assert!(
        std::fs::read_to_string(out.join("lighting.summary.txt"))
            .unwrap()
            .contains("1500 lux")
    );
    let missing = cobotsense(&["experiment", "lighting", "--out", out.to_str().unwrap()]);
    assert!(String::from_utf8_lossy(&missing.stderr).contains("--images"));
    std::fs::remove_dir_all(dir).unwrap();
}
