//! A video frame's pixels onto the page's thread, the cheapest way the browser allows. Where it has
//! WebCodecs and the frame is I420 with BT.601 colours (Chromium's fake camera, most USB webcams on
//! Linux, software-decoded video), `VideoFrame.copyTo` copies the planes as they are: a memcpy,
//! ~0.3 ms at 640x480, against ~3 ms for drawing the video into a canvas and reading it back
//! (`drawImage` converts to RGB, `getImageData` copies again). Everything else (NV12, other colour
//! matrices, odd sizes, browsers without WebCodecs, a failed copy) goes through the canvas. The I420
//! bytes are read with OpenCV's `COLOR_YUV2BGR_I420` formula, as a Y4M file would be.

use cobotsense_core::worker_protocol::FrameLayout;
use js_sys::{Array, Function, Object, Promise, Reflect, Uint8Array};
use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;
use web_sys::{CanvasRenderingContext2d, HtmlCanvasElement, HtmlVideoElement};

use crate::canvas::{context_2d, new_canvas};

/// A frame's bytes in a JS buffer (handed on to the worker as they are).
pub struct Captured {
    pub layout: FrameLayout,
    pub pixels: Uint8Array,
}

impl Captured {
    /// The same frame in a buffer of its own (for a second worker: a transferred buffer is gone).
    pub fn copy(&self) -> Self {
        Self {
            layout: self.layout,
            pixels: self.pixels.slice(0, self.pixels.length()),
        }
    }
}

/// A capture, done now (canvas) or once `copy` settles (video frame; `frame` is closed then).
pub enum Grab {
    Now(Captured),
    Later {
        copy: Promise,
        pixels: Uint8Array,
        frame: JsValue,
    },
}

/// Colour matrices the I420 reader's BT.601 formula is right for (`null`: unspecified, which
/// Chromium treats as BT.601 for camera frames).
const BT601_MATRICES: [&str; 2] = ["smpte170m", "bt470bg"];

pub struct Capture {
    canvas: HtmlCanvasElement,
    context: CanvasRenderingContext2d,
    /// Whether video frames are still worth trying for this source.
    video_frames: bool,
    /// The way the last frame came.
    last: Option<FrameLayout>,
}

impl Capture {
    pub fn new() -> Result<Self, JsValue> {
        let canvas = new_canvas(1, 1)?;
        Ok(Self {
            context: context_2d(&canvas, true)?,
            canvas,
            video_frames: true,
            last: None,
        })
    }

    /// A new source or size: try video frames again.
    pub fn reset(&mut self) {
        self.video_frames = true;
    }

    /// The way frames come now, for the numbers panel and the test hook.
    pub fn path(&self) -> &'static str {
        match self.last {
            Some(FrameLayout::I420) => "video frame (I420)",
            Some(FrameLayout::Rgba) => "canvas (RGBA)",
            None => "none yet",
        }
    }

    /// A video frame's copy failed: the canvas from now on, for this source.
    pub fn video_frame_failed(&mut self) {
        self.video_frames = false;
    }

    /// Starts capturing the frame `video` shows, `width` x `height` (its intrinsic size).
    pub fn grab(&mut self, video: &HtmlVideoElement, (width, height): (u32, u32)) -> Result<Grab, JsValue> {
        if self.video_frames {
            match copy_video_frame(video, (width, height)) {
                Ok(Some(grab)) => {
                    self.last = Some(FrameLayout::I420);
                    return Ok(grab);
                }
                // Not I420 (or not BT.601, or odd): this source goes through the canvas.
                Ok(None) | Err(_) => self.video_frames = false,
            }
        }
        if (self.canvas.width(), self.canvas.height()) != (width, height) {
            self.canvas.set_width(width);
            self.canvas.set_height(height);
        }
        self.context.draw_image_with_html_video_element(video, 0.0, 0.0)?;
        let image = self
            .context
            .get_image_data(0.0, 0.0, f64::from(width), f64::from(height))?;
        let data: js_sys::Uint8ClampedArray = Reflect::get(&image, &"data".into())?.dyn_into()?;
        self.last = Some(FrameLayout::Rgba);
        Ok(Grab::Now(Captured {
            layout: FrameLayout::Rgba,
            pixels: Uint8Array::new(&data.buffer()),
        }))
    }
}

/// Closes a `VideoFrame` (frees the camera's buffer; a camera stalls when too many stay open).
pub fn close(frame: &JsValue) {
    if let Ok(close) = Reflect::get(frame, &"close".into()).and_then(|f| f.dyn_into::<Function>()) {
        close.call0(frame).ok();
    }
}

fn string_field(object: &JsValue, name: &str) -> Option<String> {
    Reflect::get(object, &name.into()).ok()?.as_string()
}

fn number_field(object: &JsValue, name: &str) -> Option<f64> {
    Reflect::get(object, &name.into()).ok()?.as_f64()
}

/// Whether `frame` is I420, exactly `width` x `height` (even sides) and BT.601 limited range.
fn readable_as_i420(frame: &JsValue, (width, height): (u32, u32)) -> bool {
    let rect = Reflect::get(frame, &"visibleRect".into()).unwrap_or(JsValue::NULL);
    let size = (number_field(&rect, "width"), number_field(&rect, "height"));
    let colour = Reflect::get(frame, &"colorSpace".into()).unwrap_or(JsValue::NULL);
    let matrix = string_field(&colour, "matrix");
    let full_range = Reflect::get(&colour, &"fullRange".into())
        .ok()
        .and_then(|v| v.as_bool());
    string_field(frame, "format").as_deref() == Some("I420")
        && size == (Some(f64::from(width)), Some(f64::from(height)))
        && width % 2 == 0
        && height % 2 == 0
        && matrix.is_none_or(|m| BT601_MATRICES.contains(&m.as_str()))
        && full_range != Some(true)
}

/// `new VideoFrame(video)` copied in its own I420 layout, tightly packed (Y, then U, then V); `None`
/// when the frame is not readable that way.
fn copy_video_frame(video: &HtmlVideoElement, (width, height): (u32, u32)) -> Result<Option<Grab>, JsValue> {
    let constructor = Reflect::get(&js_sys::global(), &"VideoFrame".into())?;
    let Ok(constructor) = constructor.dyn_into::<Function>() else {
        return Ok(None);
    };
    let frame = Reflect::construct(&constructor, &Array::of1(video))?;
    if !readable_as_i420(&frame, (width, height)) {
        close(&frame);
        return Ok(None);
    }
    let (luma, chroma) = (width * height, (width / 2) * (height / 2));
    let plane = |offset: u32, stride: u32| -> Result<JsValue, JsValue> {
        let layout = Object::new();
        Reflect::set(&layout, &"offset".into(), &offset.into())?;
        Reflect::set(&layout, &"stride".into(), &stride.into())?;
        Ok(layout.into())
    };
    let options = Object::new();
    let planes = Array::of3(
        &plane(0, width)?,
        &plane(luma, width / 2)?,
        &plane(luma + chroma, width / 2)?,
    );
    Reflect::set(&options, &"layout".into(), &planes)?;
    let pixels = Uint8Array::new_with_length(luma + 2 * chroma);
    let copy_to: Function = Reflect::get(&frame, &"copyTo".into())?.dyn_into()?;
    let copy = match copy_to.call2(&frame, &pixels, &options) {
        Ok(promise) => promise.dyn_into::<Promise>()?,
        Err(error) => {
            close(&frame);
            return Err(error);
        }
    };
    Ok(Some(Grab::Later { copy, pixels, frame }))
}
