//! Feeds the page's camera-side experiments from the camera loop's signals: each processed frame's
//! track to seed 002's Table 1 (`tracking-table`), each classifier run to seed 004's (`cloud-rates`);
//! the lab decides whether a run wants them.

use cobotsense_core::experiments::TrackedFrame;
use cobotsense_core::experiments::tracking_table::on_reference;
use cobotsense_core::models::Detection;
use cobotsense_core::vision::Rect;
use cobotsense_core::worker_protocol::Role;
use leptos::prelude::*;

use crate::camera::Vision;
use crate::clock::now_ms;
use crate::lab::Lab;

pub fn feed_experiments(lab: RwSignal<Lab>, vision: Vision) {
    Effect::new(move |_| {
        vision.frame.track();
        if !lab.with_untracked(Lab::takes_track_frames) {
            return;
        }
        let frame = vision.track.with_untracked(|track| {
            let track = track.as_ref()?;
            let ms = vision.stats.with_untracked(|s| s.last_track_ms)?;
            let window = Rect::new(track.x, track.y, track.w, track.h);
            // The detector's latest people (a detection every few seconds, or sooner when in doubt).
            let people: Vec<Rect> = vision
                .people
                .with_untracked(|p| p.iter().map(Detection::rect).collect());
            Some(TrackedFrame {
                ms,
                window,
                on_reference: on_reference(window, track.lost, &people),
            })
        });
        lab.update(|l| l.on_track_frame(now_ms(), frame));
    });
    Effect::new(move |_| {
        if let Some((Role::Classify, ms)) = vision.last_model_run.get() {
            lab.update(|l| l.classified(ms));
        }
    });
}
