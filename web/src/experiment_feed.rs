//! Feeds the page's camera-side experiments from the camera loop's signals: each processed frame's
//! track to seed 002's Table 1 (`tracking-table`), each classifier run to seed 004's (`cloud-rates`);
//! the lab decides whether a run wants them.

use cobotsense_core::experiments::TrackedFrame;
use cobotsense_core::worker_protocol::Role;
use leptos::prelude::*;

use crate::camera::Vision;
use crate::clock::now_ms;
use crate::lab::Lab;

pub fn feed_experiments(lab: RwSignal<Lab>, vision: Vision) {
    Effect::new(move |_| {
        vision.frame.track();
        let wanted = lab.with_untracked(Lab::takes_track_frames);
        // During a run the detector looks at every frame it can: each answer checks the track of the
        // frame it saw (the camera loop's `track_on_person`), as the CLI checks every frame.
        if vision.reference_detections.get_untracked() != wanted {
            vision.reference_detections.set(wanted);
        }
        if !wanted {
            return;
        }
        let frame = vision.track.with_untracked(|track| {
            let track = track.as_ref()?;
            let (ms, on_reference) = vision
                .stats
                .with_untracked(|s| (s.last_track_ms, s.track_on_person));
            Some(TrackedFrame {
                ms: ms?,
                window: track.window(),
                on_reference,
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
