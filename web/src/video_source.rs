//! Where the camera panel's frames come from: the webcam (getUserMedia, 640x480 asked) or, when there is
//! no camera or permission is refused, the bundled demo video, with the reason said on the page.

use leptos::prelude::*;
use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;
use wasm_bindgen_futures::JsFuture;
use web_sys::{HtmlVideoElement, MediaStream, MediaStreamConstraints};

/// The demo clip `scripts/media.sh` puts in `public/media/`.
pub const DEMO_VIDEO_URL: &str = "media/demo.webm";

#[derive(Debug, Clone, PartialEq)]
pub enum VideoSource {
    Starting,
    Camera {
        label: String,
    },
    /// The demo video, and why the camera is not used.
    Demo {
        reason: String,
    },
    Failed(String),
}

impl VideoSource {
    /// "camera" | "demo" (the test hook's `source`), `None` while starting or failed.
    pub fn kind(&self) -> Option<&'static str> {
        match self {
            VideoSource::Camera { .. } => Some("camera"),
            VideoSource::Demo { .. } => Some("demo"),
            VideoSource::Starting | VideoSource::Failed(_) => None,
        }
    }

    pub fn describe(&self) -> String {
        match self {
            VideoSource::Starting => "starting the camera…".into(),
            VideoSource::Camera { label } => format!("camera: {label}"),
            VideoSource::Demo { reason } => format!("demo video (pedestrians, 10 fps): {reason}"),
            VideoSource::Failed(reason) => format!("no video: {reason}"),
        }
    }
}

/// A rejected promise's DOMException as "Name: message".
fn dom_error(error: &JsValue) -> String {
    let field = |name: &str| {
        js_sys::Reflect::get(error, &name.into())
            .ok()
            .and_then(|v| v.as_string())
    };
    match (field("name"), field("message")) {
        (Some(name), Some(message)) if !message.is_empty() => format!("{name}: {message}"),
        (Some(name), _) => name,
        _ => "unknown error".into(),
    }
}

/// Resolutions offered in the picker; the first is the default.
pub const RESOLUTIONS: [(u32, u32); 3] = [(640, 480), (320, 240), (1280, 720)];

/// Which camera and size to ask for.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CameraChoice {
    /// A `deviceId` from `enumerateDevices`; `None` = the browser's default camera.
    pub device_id: Option<String>,
    /// Index into [`RESOLUTIONS`].
    pub resolution: usize,
}

/// The video inputs the browser lists: (deviceId, label). Labels are empty until permission is given.
pub async fn cameras() -> Result<Vec<(String, String)>, JsValue> {
    let devices = web_sys::window()
        .ok_or("no window")?
        .navigator()
        .media_devices()?;
    let list = JsFuture::from(devices.enumerate_devices()?).await?;
    let field = |device: &JsValue, name: &str| {
        js_sys::Reflect::get(device, &name.into())
            .ok()
            .and_then(|v| v.as_string())
            .unwrap_or_default()
    };
    Ok(js_sys::Array::from(&list)
        .iter()
        .filter(|d| field(d, "kind") == "videoinput")
        .enumerate()
        .map(|(i, d)| {
            let label = field(&d, "label");
            let label = if label.is_empty() {
                format!("camera {}", i + 1)
            } else {
                label
            };
            (field(&d, "deviceId"), label)
        })
        .collect())
}

async fn open_camera(video: &HtmlVideoElement, choice: &CameraChoice) -> Result<String, JsValue> {
    let devices = web_sys::window()
        .ok_or("no window")?
        .navigator()
        .media_devices()?;
    let constraints = MediaStreamConstraints::new();
    let (width, height) = RESOLUTIONS
        .get(choice.resolution)
        .copied()
        .unwrap_or(RESOLUTIONS[0]);
    let device = choice
        .device_id
        .as_ref()
        .map(|id| {
            format!(
                r#","deviceId":{{"exact":{}}}"#,
                serde_json::Value::from(id.as_str())
            )
        })
        .unwrap_or_default();
    let wanted = js_sys::JSON::parse(&format!(
        r#"{{"width":{{"ideal":{width}}},"height":{{"ideal":{height}}}{device}}}"#
    ))?;
    constraints.set_video(&wanted);
    let stream: MediaStream = JsFuture::from(devices.get_user_media_with_constraints(&constraints)?)
        .await?
        .dyn_into()?;
    let label = stream
        .get_video_tracks()
        .get(0)
        .dyn_into::<web_sys::MediaStreamTrack>()
        .map(|t| t.label())
        .unwrap_or_default();
    video.set_src_object(Some(&stream));
    Ok(if label.is_empty() { "webcam".into() } else { label })
}

/// Stops the camera stream playing in `video`, if any.
fn stop_stream(video: &HtmlVideoElement) {
    if let Some(stream) = video.src_object() {
        for track in stream.get_tracks().iter() {
            if let Ok(track) = track.dyn_into::<web_sys::MediaStreamTrack>() {
                track.stop();
            }
        }
    }
    video.set_src_object(None);
}

/// Starts the camera `choice` names, or the demo video, into `video`; `source` follows.
pub fn start(video: HtmlVideoElement, source: RwSignal<VideoSource>, choice: CameraChoice) {
    wasm_bindgen_futures::spawn_local(async move {
        video.set_muted(true);
        stop_stream(&video);
        match open_camera(&video, &choice).await {
            Ok(label) => source.set(VideoSource::Camera { label }),
            Err(error) => {
                video.set_src(DEMO_VIDEO_URL);
                video.set_loop(true);
                source.set(VideoSource::Demo {
                    reason: format!("no camera ({})", dom_error(&error)),
                });
            }
        }
        if let Ok(playing) = video.play()
            && let Err(error) = JsFuture::from(playing).await
        {
            source.set(VideoSource::Failed(format!(
                "the video does not play: {}",
                dom_error(&error)
            )));
        }
    });
}
