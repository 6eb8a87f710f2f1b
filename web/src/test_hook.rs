//! `window.cobotsense.state()`: the app's live state as a plain JS object, for end-to-end tests.

use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;

use crate::camera::Vision;
use crate::cloud_view::CloudStats;
use crate::connection::Connection;
use crate::lab::Phase;
use crate::live::Live;
use crate::safety_feed::SafetyState;
use crate::video_source::VideoSource;
use leptos::prelude::*;

/// The state as JSON; the shape is fixed by docs/test-hook.md and grows with each feature.
pub fn snapshot(
    live: &Live,
    video: &VideoSource,
    vision: &Vision,
    cloud: &CloudStats,
    safety: &SafetyState,
) -> serde_json::Value {
    let connection = live.connection.get_untracked();
    let sonar = live.sonar.get_untracked();
    let tof = live.tof.get_untracked();
    let stats = vision.stats.get_untracked();
    let (people, objects) = (vision.people.get_untracked(), vision.objects.get_untracked());
    let detections: Vec<_> = people
        .iter()
        .chain(&objects)
        .map(|d| serde_json::json!({ "label": d.label, "score": d.score, "box_xyxy_px": d.box_xyxy_px }))
        .collect();
    let models: serde_json::Map<String, serde_json::Value> = vision
        .models
        .get_untracked()
        .into_iter()
        .map(|(role, state)| {
            (
                role.name().to_owned(),
                serde_json::to_value(state).unwrap_or_default(),
            )
        })
        .collect();
    let decision = safety.decision.as_ref();
    let lab = live.lab.get_untracked();
    let cells = live.cells.get_untracked();
    serde_json::json!({
        "sensors": {
            "connected": matches!(connection, Connection::Open(_)),
            "hcsr04": sonar.latest,
            "tof": tof.latest,
            "rates_hz": { "hcsr04": sonar.rate.hz(), "tof": tof.rate.hz() },
            "cell": cells.shown(),
            "cells": cells.cells,
        },
        "safety": {
            "zone": decision.map(|d| d.zone.name()),
            "distance_m": decision.and_then(|d| d.distance_m),
            "reason": decision.map(|d| d.reason.clone()),
            "input": decision.and_then(|d| d.input),
            "protective_m": decision.and_then(|d| d.protective_m),
            "warning_m": decision.and_then(|d| d.warning_m),
            "changes": safety.monitor.log().count(),
        },
        "experiment": {
            "name": lab.kind.name(),
            "simulated": lab.simulated,
            "phase": match &lab.phase {
                Phase::Failed(why) => format!("failed: {why}"),
                phase => phase.name().to_owned(),
            },
            "progress": lab.progress(),
            "samples": lab.samples,
            "summary": lab.report.as_ref().map(|r| r.summary.clone()),
            "csv": lab.report.as_ref().map(|r| r.table.to_csv()),
        },
        "frame": vision.frame.get_untracked(),
        "media_time": vision.media_time.get_untracked(),
        "frame_size": vision.size.get_untracked(),
        "running": vision.running.get_untracked(),
        "track": vision.track.get_untracked(),
        "people": people,
        "detections": detections,
        "labels": vision.labels.get_untracked(),
        "models": models,
        "fps": stats.fps(),
        "model_fps": stats.model_fps(),
        "model_runs": stats.model_runs,
        "timings_ms": stats.timings_ms,
        "capture_path": stats.capture_path,
        "overlay_latency_ms": stats.overlay_latency_ms,
        "detect_latency_ms": stats.detect_latency_ms,
        "detect_delay_ms": stats.detect_delay_ms,
        "problem": vision.problem.get_untracked(),
        "cloud": {
            "points": cloud.points,
            "backend": cloud.backend,
            "source": cloud.source.name(),
            "build_ms": cloud.build_ms,
            "render_ms": cloud.render_ms,
            "fps": cloud.fps,
            "refresh_delay_ms": cloud.refresh_delay_ms,
            "problem": cloud.problem,
            "scene_lines": cloud.scene_lines,
            "tof_drawn": cloud.tof_drawn,
        },
        "source": video.kind(),
        "video": video.describe(),
        "bridge": {
            "state": connection.label(),
            "detail": connection.describe(),
            "session_id": match &connection {
                Connection::Open(hello) => Some(hello.session_id.clone()),
                _ => None,
            },
            "source": match &connection {
                Connection::Open(hello) => serde_json::to_value(hello.source).ok(),
                _ => None,
            },
        },
        "sonar": {
            "samples": sonar.samples,
            "no_echo": sonar.no_echo,
            "rate_hz": sonar.rate.hz(),
            "latest": sonar.latest,
        },
        "tof": {
            "samples": tof.samples,
            "invalid": tof.invalid,
            "rate_hz": tof.rate.hz(),
            "latest": tof.latest,
        },
    })
}

/// Installs `window.cobotsense = { state() }`.
pub fn install(
    live: Live,
    video: RwSignal<VideoSource>,
    vision: Vision,
    cloud: RwSignal<CloudStats>,
    safety: RwSignal<SafetyState>,
) -> Result<(), JsValue> {
    let window = web_sys::window().ok_or("no window")?;
    let state = Closure::<dyn Fn() -> JsValue>::new(move || {
        let json = safety.with_untracked(|safety| {
            snapshot(
                &live,
                &video.get_untracked(),
                &vision,
                &cloud.get_untracked(),
                safety,
            )
            .to_string()
        });
        js_sys::JSON::parse(&json).unwrap_or(JsValue::NULL)
    });
    let hook = js_sys::Object::new();
    js_sys::Reflect::set(&hook, &"state".into(), state.as_ref().unchecked_ref())?;
    // The hook lives as long as the page.
    state.forget();
    js_sys::Reflect::set(&window, &"cobotsense".into(), &hook)?;
    Ok(())
}
