//! What is fuzzed: every parser of outside input, each given raw bytes exactly as it would get them
//! (a serial port's bytes, a page's WebSocket text, a dropped file, a recording).

use std::path::Path;

use cobotsense_core::cloud::{DepthPng, Intrinsics};
use cobotsense_core::pipeline::Pipeline;
use cobotsense_core::protocol::Message;
use cobotsense_core::serial::{LineFramer, parse_line};
use cobotsense_core::ultrasonic::sonar::{ErrorBudget, SonarGeometry};
use cobotsense_core::ultrasonic::tof::TofGeometry;
use cobotsense_core::vision::y4m::Y4m;

#[path = "../../src/record/raw_lines.rs"]
#[allow(dead_code)] // the harness only parses bytes; the file reader is the bridge's
mod raw_lines;

/// One fuzz target: its corpus folder's name, the longest input it is given, and the code under test.
pub struct Target {
    pub name: &'static str,
    pub max_len: usize,
    pub run: fn(&[u8]),
}

pub const TARGETS: &[Target] = &[
    Target {
        name: "serial",
        max_len: 4096,
        run: serial,
    },
    Target {
        name: "control",
        max_len: 4096,
        run: control,
    },
    Target {
        name: "y4m",
        max_len: 16384,
        run: y4m,
    },
    Target {
        name: "depth_png",
        max_len: 16384,
        run: depth_png,
    },
    Target {
        name: "intrinsics",
        max_len: 4096,
        run: intrinsics,
    },
    Target {
        name: "mcap",
        max_len: 8192,
        run: mcap,
    },
];

/// A serial port's bytes: the live framing and line grammar, then the sample pipeline (triangulation,
/// TOF pose, jump correction) on every line that parses, as the bridge runs them.
/// One pipeline for the whole run, as a port's: its history (jump correction, sequence checks) sees
/// the inputs one after another.
fn serial(bytes: &[u8]) {
    thread_local! {
        static PIPELINE: std::cell::RefCell<Pipeline> = std::cell::RefCell::new(Pipeline::new(
            SonarGeometry::default(),
            ErrorBudget::default(),
            TofGeometry::default().layout().expect("the default TOF geometry is valid"),
            true,
        ));
        static CLOCK_NS: std::cell::Cell<u64> = const { std::cell::Cell::new(1_000_000_000) };
    }
    let mut framer = LineFramer::new();
    PIPELINE.with_borrow_mut(|pipeline| {
        framer.push(bytes, |framed| {
            if let Ok(line) = framed
                .map_err(|_| ())
                .and_then(|bytes| parse_line(bytes).map_err(|_| ()))
            {
                let t_ns = CLOCK_NS.get() + 16_666_667;
                CLOCK_NS.set(t_ns);
                // Every sample must serialise (no NaN reaches the JSON).
                std::hint::black_box(pipeline.sample(&line, t_ns).to_json());
            }
        });
    });
}

/// A page's text message (`control`, `watch`) on `/ws`.
fn control(bytes: &[u8]) {
    let _ = std::hint::black_box(Message::from_json(&String::from_utf8_lossy(bytes)));
}

/// A Y4M clip (`cobotsense track`, the bench).
fn y4m(bytes: &[u8]) {
    if let Ok(clip) = Y4m::parse(bytes) {
        std::hint::black_box(clip.frames().len());
    }
}

/// A 16-bit depth PNG (`cobotsense cloud`, files dropped on the 3D view).
fn depth_png(bytes: &[u8]) {
    let _ = std::hint::black_box(DepthPng::decode(bytes));
}

/// A camera intrinsics JSON (beside a depth PNG).
fn intrinsics(bytes: &[u8]) {
    let _ = std::hint::black_box(Intrinsics::from_json(&String::from_utf8_lossy(bytes)));
}

/// An MCAP recording (`--replay`, `cobotsense export`).
fn mcap(bytes: &[u8]) {
    let _ = std::hint::black_box(raw_lines::parse_raw_lines(bytes, Path::new("fuzz.mcap")));
}
