//! The camera panel (seeds 002 and 004): the video with its overlay (track, detections, labels), the
//! models' loading state, the per-stage numbers, and the controls (start/stop, CAMShift parameters,
//! detector threshold, back-projection view, drag a box to track by hand).

pub mod capture;
pub mod frame_loop;
pub mod overlay;
pub mod signals;
mod video_frames;
pub mod worker_link;
pub mod workers;

use std::cell::RefCell;
use std::rc::Rc;

use cobotsense_core::worker_protocol::{ModelState, Role};
use leptos::prelude::*;

use crate::tracking::TrackSettings;
use crate::video_source::{self, CameraChoice, RESOLUTIONS, VideoSource};
use frame_loop::Drag;
pub use signals::Vision;

/// Mouse position in frame pixels (the canvas is scaled by CSS).
fn frame_point(event: &leptos::ev::MouseEvent) -> Option<(f64, f64)> {
    use wasm_bindgen::JsCast;
    let canvas: web_sys::HtmlCanvasElement = event.target()?.dyn_into().ok()?;
    let rect = canvas.get_bounding_client_rect();
    if rect.width() <= 0.0 || rect.height() <= 0.0 {
        return None;
    }
    let x = (f64::from(event.client_x()) - rect.left()) * f64::from(canvas.width()) / rect.width();
    let y = (f64::from(event.client_y()) - rect.top()) * f64::from(canvas.height()) / rect.height();
    Some((x, y))
}

#[component]
pub fn CameraPanel(
    source: RwSignal<VideoSource>,
    vision: Vision,
    cloud: StoredValue<Rc<RefCell<crate::cloud_view::feed::CloudFeed>>, LocalStorage>,
) -> impl IntoView {
    let cloud = cloud.get_value();
    let video_ref = NodeRef::<leptos::html::Video>::new();
    let overlay_ref = NodeRef::<leptos::html::Canvas>::new();
    let choice = RwSignal::new(CameraChoice::default());
    let cameras = RwSignal::new(Vec::<(String, String)>::new());
    // Once a camera is open its label (and the others') can be listed; a new choice reopens the stream.
    Effect::new(move |_| {
        if source.with(|s| matches!(s, VideoSource::Camera { .. })) {
            wasm_bindgen_futures::spawn_local(async move {
                if let Ok(list) = video_source::cameras().await {
                    cameras.set(list);
                }
            });
        }
    });
    let reopen = move |next: CameraChoice| {
        choice.set(next.clone());
        if let Some(video) = video_ref.get_untracked() {
            video_source::start(video, source, next);
        }
    };
    let drag = Rc::new(RefCell::new(Drag::default()));
    let drag_for_loop = drag.clone();
    // The frame loop lives as long as the panel: dropped with this value, it stops.
    let frames = StoredValue::new_local(None::<video_frames::VideoFrameLoop>);
    Effect::new(move |started: Option<bool>| {
        if started == Some(true) {
            return true;
        }
        match (video_ref.get(), overlay_ref.get()) {
            (Some(video), Some(overlay)) => {
                video_source::start(video.clone(), source, choice.get_untracked());
                match frame_loop::start(video, overlay, vision, drag_for_loop.clone(), cloud.clone()) {
                    Ok(running) => frames.set_value(Some(running)),
                    Err(error) => vision
                        .problem
                        .set(Some(format!("cannot process frames: {error:?}"))),
                }
                true
            }
            _ => false,
        }
    });
    let (down, moved, up) = (drag.clone(), drag.clone(), drag);
    let on_down = move |event: leptos::ev::MouseEvent| {
        if let Some(point) = frame_point(&event) {
            *down.borrow_mut() = Drag {
                from: Some(point),
                to: point,
                done: false,
            };
        }
    };
    let on_move = move |event: leptos::ev::MouseEvent| {
        let mut drag = moved.borrow_mut();
        if let (Some(_), Some(point)) = (drag.from, frame_point(&event)) {
            drag.to = point;
        }
    };
    let on_up = move |event: leptos::ev::MouseEvent| {
        let mut drag = up.borrow_mut();
        if let (Some(_), Some(point)) = (drag.from, frame_point(&event)) {
            drag.to = point;
            drag.done = true;
        }
    };
    view! {
        <p class="source" data-source=move || source.with(|s| s.kind().unwrap_or("none"))>
            {move || source.with(VideoSource::describe)}
        </p>
        <Show when=move || source.with(|s| matches!(s, VideoSource::Camera { .. }))>
            <div class="controls camera-picker">
                <label>"camera "
                    <select on:change=move |e| {
                        let id = event_target_value(&e);
                        reopen(CameraChoice { device_id: (!id.is_empty()).then_some(id), ..choice.get_untracked() });
                    }>
                        <option value="">"(default)"</option>
                        {move || cameras.get().into_iter().map(|(id, label)| view! { <option value=id>{label}</option> }).collect_view()}
                    </select>
                </label>
                <label>"resolution "
                    <select on:change=move |e| {
                        if let Ok(resolution) = event_target_value(&e).parse::<usize>() {
                            reopen(CameraChoice { resolution, ..choice.get_untracked() });
                        }
                    }>
                        {RESOLUTIONS.iter().enumerate().map(|(i, (w, h))| view! { <option value=i.to_string()>{format!("{w}×{h}")}</option> }).collect_view()}
                    </select>
                </label>
            </div>
        </Show>
        <div class="feed-wrap">
            <video node_ref=video_ref class="feed" playsinline=true muted=true width="640" height="480"></video>
            <canvas node_ref=overlay_ref class="overlay" width="640" height="480"
                title="drag a box around a person to track by hand"
                on:mousedown=on_down on:mousemove=on_move on:mouseup=on_up></canvas>
        </div>
        <ModelStates vision=vision />
        {move || vision.problem.get().map(|p| view! { <p class="flag bad problem">{p}</p> })}
        <Controls vision=vision />
        <StatsTable vision=vision />
    }
}

fn describe(role: Role, state: &ModelState) -> String {
    let what = match role {
        Role::Person => "person detector",
        Role::Classify => "classifier",
        Role::Objects => "object detector",
    };
    match state {
        ModelState::Downloading { received, total } => match total {
            Some(total) if *total > 0 => {
                format!(
                    "{what}: downloading {:.0} %",
                    *received as f64 * 100.0 / *total as f64
                )
            }
            _ => format!("{what}: downloading {:.1} MB", *received as f64 / 1e6),
        },
        ModelState::Compiling => format!("{what}: loading"),
        ModelState::Ready {
            name,
            download_ms,
            compile_ms,
        } => format!("{what}: {name} (download {download_ms:.0} ms, compile {compile_ms:.0} ms)"),
        ModelState::Failed { message } => {
            let hint = if role == Role::Person {
                "; drag a box to track by hand"
            } else {
                ""
            };
            format!("{what} failed: {message}. Make the models with scripts/models.sh and reload{hint}")
        }
    }
}

#[component]
fn ModelStates(vision: Vision) -> impl IntoView {
    view! {
        <ul class="models">
            {move || vision.models.get().into_iter().map(|(role, state)| {
                let failed = matches!(state, ModelState::Failed { .. });
                let ready = matches!(state, ModelState::Ready { .. });
                view! {
                    <li data-role=role.name() class:bad=failed class:ready=ready>{describe(role, &state)}</li>
                }
            }).collect_view()}
        </ul>
    }
}

/// A number input bound to one CAMShift setting.
fn number_input(
    vision: Vision,
    label: &'static str,
    step: &'static str,
    get: fn(&TrackSettings) -> f64,
    set: fn(&mut TrackSettings, f64),
) -> impl IntoView {
    let on_change = move |event: leptos::ev::Event| {
        if let Ok(value) = event_target_value(&event).parse::<f64>() {
            let mut next = vision.settings.get_untracked();
            set(&mut next, value);
            if next.config().is_ok() && (0.0..=1.0).contains(&next.threshold) {
                vision.settings.set(next);
                vision.problem.set(None);
            } else {
                vision.problem.set(Some(format!("{label} {value} is not usable")));
            }
        }
    };
    view! {
        <label>{label} " "
            <input type="number" step=step data-setting=label
                prop:value=move || vision.settings.with(get).to_string() on:change=on_change />
        </label>
    }
}

#[component]
fn Controls(vision: Vision) -> impl IntoView {
    view! {
        <div class="controls">
            <button on:click=move |_| vision.running.update(|r| *r = !*r)>
                {move || if vision.running.get() { "stop" } else { "start" }}
            </button>
            <label>
                <input type="checkbox" prop:checked=move || vision.show_backprojection.get()
                    on:change=move |_| vision.show_backprojection.update(|b| *b = !*b) />
                " back-projection"
            </label>
            {number_input(vision, "bins", "1", |s| s.bins as f64, |s, v| s.bins = v.clamp(1.0, 256.0) as usize)}
            {number_input(vision, "smin", "1", |s| f64::from(s.s_min), |s, v| s.s_min = v.clamp(0.0, 255.0) as u8)}
            {number_input(vision, "vmin", "1", |s| f64::from(s.v_min), |s, v| s.v_min = v.clamp(0.0, 255.0) as u8)}
            {number_input(vision, "vmax", "1", |s| f64::from(s.v_max), |s, v| s.v_max = v.clamp(0.0, 255.0) as u8)}
            {number_input(vision, "iterations", "1", |s| f64::from(s.max_iter), |s, v| s.max_iter = v.clamp(1.0, 1000.0) as u32)}
            {number_input(vision, "eps", "0.1", |s| s.eps_px, |s, v| s.eps_px = v)}
            {number_input(vision, "threshold", "0.05", |s| f64::from(s.threshold), |s, v| s.threshold = v as f32)}
        </div>
    }
}

#[component]
fn StatsTable(vision: Vision) -> impl IntoView {
    let ms = move |stage: &'static str| {
        move || {
            vision
                .stats
                .with(|s| s.timings_ms.get(stage).map_or("—".into(), |v| format!("{v:.1}")))
        }
    };
    let model_fps = move |role: &'static str| {
        move || {
            vision
                .stats
                .with(|s| s.model_fps().get(role).map_or("—".into(), |v| format!("{v:.1}")))
        }
    };
    view! {
        <table class="values stats">
            <tr><th>"capture"</th><td title=move || vision.stats.with(|s| s.capture_path.unwrap_or("none yet"))>{ms("capture")} " ms"</td><th>"back-projection"</th><td>{ms("backproject")} " ms"</td></tr>
            <tr><th>"CAMShift"</th><td>{ms("camshift")} " ms"</td><th>"main thread / frame"</th><td>{ms("main_thread")} " ms"</td></tr>
            <tr><th>"detection"</th><td title="the model alone / with the frame's resize and the boxes' decoding">{ms("person_model")} " / " {ms("person")} " ms"</td>
                <th>"classification"</th><td title="the model alone / with the frame's resize and the softmax">{ms("classify_model")} " / " {ms("classify")} " ms"</td></tr>
            <tr><th>"objects"</th><td title="the model alone / with the frame's resize and the boxes' decoding">{ms("objects_model")} " / " {ms("objects")} " ms"</td><th>"frame → overlay"</th>
                <td>{move || vision.stats.with(|s| s.overlay_latency_ms.map_or("—".into(), |v| format!("{v:.1} ms")))}</td></tr>
            <tr><th>"video"</th><td>{move || vision.stats.with(|s| format!("{:.1} fps", s.fps()))}</td>
                <th>"models"</th><td>{model_fps("person")} " / " {model_fps("classify")} " / " {model_fps("objects")} " runs/s"</td></tr>
            <tr><th>"window"</th><td>{move || vision.track.with(|t| t.map_or("no track".into(), |t| format!("{}×{} px", t.w, t.h)))}</td>
                <th>"track quality"</th><td>{move || vision.track.with(|t| t.map_or("—".into(), |t| format!("{:.2}{}", t.quality, if t.lost { " (lost)" } else { "" })))}</td></tr>
        </table>
    }
}
