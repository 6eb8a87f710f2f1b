//! A seed 004 Table 1 run's side of the 3D view's loop: on each animation frame, builds the cloud of the
//! frame the run says is due (from the camera's newest frame, at the run's rate), and reports each
//! built cloud to the run once it has been on screen.

use cobotsense_core::cloud::pseudo_depth;
use cobotsense_core::vision::{PackedFrame, PixelFormat};
use leptos::prelude::*;

use super::feed::CloudFeed;
use crate::clock::now_ms;
use crate::lab::Lab;

/// A run with no camera frame this long fails with a message instead of waiting for ever, ms.
const NO_FRAME_TIMEOUT_MS: f64 = 5000.0;

/// A cloud the run built and the view drew, reported to the run one frame later.
#[derive(Debug, Clone, Copy, PartialEq)]
struct DrawnFrame {
    /// When its camera frame arrived, ms (page clock).
    arrival_ms: f64,
    build_ms: f64,
    render_ms: f64,
    points: usize,
}

/// The loop's state for the run in progress (reset when no run drives the view).
#[derive(Debug, Default)]
pub struct TableOneDriver {
    /// When the run first polled.
    since_ms: Option<f64>,
    /// The arrival time of the frame built and not drawn yet.
    pending_arrival_ms: Option<f64>,
    /// The frame drawn in the last callback: on screen by the next callback, which is when it counts as
    /// refreshed (the GPU's work and the page's compositing included, not only the draw call's CPU time).
    drawn: Option<DrawnFrame>,
}

impl TableOneDriver {
    /// One animation frame of the run, before the view takes the feed's cloud: reports the frame drawn
    /// last time, then builds the due frame's cloud into `feed` (or fails the run when no camera frames
    /// come).
    pub fn poll(&mut self, feed: &mut CloudFeed, lab: RwSignal<Lab>, now: f64) {
        let since = *self.since_ms.get_or_insert(now);
        if let Some(drawn) = self.drawn.take() {
            lab.update(|l| {
                l.cloud_drawn(
                    drawn.arrival_ms,
                    now,
                    drawn.build_ms,
                    drawn.render_ms,
                    drawn.points,
                )
            });
        }
        let taken = lab.try_update_untracked(|l| (l.take_cloud_frame(now), l.drives_cloud()));
        let Some((due, still_running)) = taken else {
            return;
        };
        if !still_running {
            lab.notify();
        }
        let Some(arrival) = due else {
            return;
        };
        let (width, height) = feed.frame_size;
        let CloudFeed {
            frame_rgba,
            cloud,
            stride,
            ..
        } = &mut *feed;
        let started = now_ms();
        let built = PackedFrame::new(width, height, PixelFormat::Rgba, frame_rgba)
            .map_err(|e| e.to_string())
            .and_then(|frame| pseudo_depth(&frame, *stride, cloud).map_err(|e| e.to_string()));
        match built {
            Ok(_) => {
                feed.build_ms = now_ms() - started;
                feed.captured_ms = arrival;
                feed.fresh = true;
                self.pending_arrival_ms = Some(arrival);
            }
            Err(_) if frame_rgba.is_empty() && now - since < NO_FRAME_TIMEOUT_MS => {}
            Err(why) => lab.update(|l| {
                l.fail(format!(
                    "no camera frames for the 3D view ({why}): start the webcam or the demo video"
                ))
            }),
        }
    }

    /// The view just drew (in `render_ms`): the cloud built for the run, if that was it, is reported at
    /// the next poll.
    pub fn on_drawn(&mut self, render_ms: f64, feed: &CloudFeed) {
        if let Some(arrival_ms) = self.pending_arrival_ms.take() {
            self.drawn = Some(DrawnFrame {
                arrival_ms,
                build_ms: feed.build_ms,
                render_ms,
                points: feed.cloud.len(),
            });
        }
    }
}
