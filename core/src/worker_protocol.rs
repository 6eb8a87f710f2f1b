//! Messages between the page and its inference workers (Web Workers running the models off the UI
//! thread). A worker's first message is `{ module }`, the worker's compiled `WebAssembly.Module` (the page
//! compiles it once for all its workers); every later message is a JS object `{ json, pixels? }`: `json`
//! is one of these types as JSON text, `pixels` a transferred `ArrayBuffer` holding a frame's bytes (RGBA,
//! or I420 as a video frame gives them). One definition for both sides.

use serde::{Deserialize, Serialize};

use crate::models::{Detection, NodeTime, OpTime, Prediction};
use crate::vision::{AnyFrame, I420Frame, PackedFrame, PixelFormat, VisionError};

crate::named_enum! {
    /// What a model is used for in the app.
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
    pub enum Role("role") {
        /// Starts and restarts the CAMShift track (seed 002).
        Person = "person",
        /// Top-3 labels of the frame (seed 004).
        Classify = "classify",
        /// The 24-class OIDv4 detector.
        Objects = "objects",
    }
}

impl Role {
    /// The name of the model-alone time in the page's timings (`person_model`, ...).
    pub fn model_timing(self) -> &'static str {
        match self {
            Role::Person => "person_model",
            Role::Classify => "classify_model",
            Role::Objects => "objects_model",
        }
    }
}

/// How a frame message's `pixels` are laid out.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FrameLayout {
    /// Packed RGBA, 4 bytes per pixel (a canvas' `ImageData`).
    #[default]
    Rgba,
    /// Planar 4:2:0, Y then U then V, tightly packed (a WebCodecs `VideoFrame` copied in its own format).
    I420,
}

impl FrameLayout {
    /// `pixels` read as a `width` x `height` frame of this layout; a buffer that does not hold one is an
    /// error saying why.
    pub fn frame(self, width: usize, height: usize, pixels: &[u8]) -> Result<AnyFrame<'_>, VisionError> {
        Ok(match self {
            FrameLayout::Rgba => {
                AnyFrame::Packed(PackedFrame::new(width, height, PixelFormat::Rgba, pixels)?)
            }
            FrameLayout::I420 => AnyFrame::I420(I420Frame::from_bytes(width, height, pixels)?),
        })
    }
}

/// Page -> worker.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum ToWorker {
    /// Fetch and compile the model whose card is at `card_url` (relative to the page) for `role`.
    Load { role: Role, card_url: String },
    /// Time `runs` runs of `role`'s model node by node, summed per operator kind (where its time goes in
    /// this browser; answered with [`FromWorker::Profile`]).
    Profile { role: Role, runs: usize },
    /// Run `roles` on the frame in `pixels` (`width` x `height`, laid out as `layout`).
    Frame {
        id: u64,
        width: usize,
        height: usize,
        #[serde(default)]
        layout: FrameLayout,
        roles: Vec<Role>,
        /// Score threshold for the detectors.
        threshold: f32,
    },
}

/// Where a model is in its loading.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "state", rename_all = "snake_case")]
pub enum ModelState {
    Downloading {
        received: u64,
        total: Option<u64>,
    },
    Compiling,
    Ready {
        name: String,
        download_ms: f64,
        compile_ms: f64,
    },
    Failed {
        message: String,
    },
}

/// One role's output for a frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "output", rename_all = "snake_case")]
pub enum Outcome {
    Detections { detections: Vec<Detection> },
    Labels { labels: Vec<Prediction> },
    Failed { message: String },
}

/// One role's answer for a frame, with its times.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RoleResult {
    pub role: Role,
    pub outcome: Outcome,
    /// The whole role, ms: the frame's resize and normalisation, the model, the outputs' decoding.
    pub ms: f64,
    /// The model alone, ms (as a runtime's own benchmark times it); 0 when the role failed.
    pub model_ms: f64,
}

/// Worker -> page.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum FromWorker {
    /// The worker's wasm is running and takes messages.
    Ready,
    /// The worker could not start (its wasm did not instantiate): none of its roles will run.
    Failed {
        message: String,
    },
    Model {
        role: Role,
        state: ModelState,
    },
    /// Results for frame `id`, one per role asked for.
    Result {
        id: u64,
        outcomes: Vec<RoleResult>,
    },
    /// `role`'s model profile (operator kinds and the slowest nodes, slowest first), or why there is none.
    Profile {
        role: Role,
        kinds: Vec<OpTime>,
        #[serde(default)]
        slowest: Vec<NodeTime>,
        problem: Option<String>,
    },
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;
    use crate::vision::ColorFrame;

    #[test]
    fn a_layout_reads_its_pixels_as_the_frame_it_names() {
        let (width, height) = (6, 4);
        let rgba: Vec<u8> = (0..width * height * 4).map(|i| (i * 37 % 251) as u8).collect();
        let i420: Vec<u8> = (0..width * height * 3 / 2)
            .map(|i| (i * 53 % 241) as u8)
            .collect();
        let rows = |frame: &dyn Fn(usize, &mut [[u8; 3]])| {
            (0..height)
                .map(|y| {
                    let mut row = vec![[0u8; 3]; width];
                    frame(y, &mut row);
                    row
                })
                .collect::<Vec<_>>()
        };
        let any = FrameLayout::Rgba.frame(width, height, &rgba).unwrap();
        let packed = PackedFrame::new(width, height, PixelFormat::Rgba, &rgba).unwrap();
        assert_eq!((any.width(), any.height()), (width, height));
        assert_eq!(
            rows(&|y, out| any.rgb_row(y, 0, out)),
            rows(&|y, out| packed.rgb_row(y, 0, out))
        );
        let any = FrameLayout::I420.frame(width, height, &i420).unwrap();
        let planar = I420Frame::from_bytes(width, height, &i420).unwrap();
        assert_eq!(
            rows(&|y, out| any.rgb_row(y, 0, out)),
            rows(&|y, out| planar.rgb_row(y, 0, out))
        );
        let (mut packed_out, mut any_out) = (Vec::new(), Vec::new());
        planar.to_packed(PixelFormat::Bgr, &mut packed_out);
        any.to_packed(PixelFormat::Bgr, &mut any_out);
        assert_eq!(any_out, packed_out);
        // A buffer of the other layout's length is refused, saying what it expected.
        let error = FrameLayout::I420
            .frame(width, height, &rgba)
            .unwrap_err()
            .to_string();
        assert!(error.contains("I420"), "{error}");
        assert!(FrameLayout::Rgba.frame(width, height, &i420).is_err());
    }

    #[test]
    fn messages_round_trip_as_tagged_json() {
        let load = ToWorker::Load {
            role: Role::Person,
            card_url: "models/person_ssdlite_mbv2.json".into(),
        };
        let text = serde_json::to_string(&load).unwrap();
        assert_eq!(
            text,
            r#"{"kind":"load","role":"person","card_url":"models/person_ssdlite_mbv2.json"}"#
        );
        assert_eq!(serde_json::from_str::<ToWorker>(&text).unwrap(), load);
        let result = FromWorker::Result {
            id: 7,
            outcomes: vec![RoleResult {
                role: Role::Classify,
                outcome: Outcome::Labels {
                    labels: vec![Prediction {
                        id: 967,
                        label: "espresso".into(),
                        prob: 0.5,
                    }],
                },
                ms: 41.0,
                model_ms: 39.5,
            }],
        };
        let text = serde_json::to_string(&result).unwrap();
        assert_eq!(serde_json::from_str::<FromWorker>(&text).unwrap(), result);
        // What public/worker.js posts when the wasm does not start.
        let failed = r#"{"kind":"failed","message":"worker failed to start: CompileError"}"#;
        assert_eq!(
            serde_json::from_str::<FromWorker>(failed).unwrap(),
            FromWorker::Failed {
                message: "worker failed to start: CompileError".into()
            }
        );
    }
}
