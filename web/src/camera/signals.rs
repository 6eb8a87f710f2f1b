//! The camera panel's reactive state: what the UI draws and `window.cobotsense.state()` reports.

use cobotsense_core::models::{Detection, Prediction};
use cobotsense_core::worker_protocol::{ModelState, Role};
use leptos::prelude::*;

use crate::tracking::{TrackSettings, TrackView};
use crate::vision_stats::Stats;

#[derive(Debug, Clone, Copy)]
pub struct Vision {
    /// Frames processed since the page loaded.
    pub frame: RwSignal<u64>,
    /// The last processed frame's media time, s (requestVideoFrameCallback's `mediaTime`).
    pub media_time: RwSignal<Option<f64>>,
    pub size: RwSignal<(u32, u32)>,
    pub track: RwSignal<Option<TrackView>>,
    pub people: RwSignal<Vec<Detection>>,
    pub objects: RwSignal<Vec<Detection>>,
    pub labels: RwSignal<Vec<Prediction>>,
    pub models: RwSignal<Vec<(Role, ModelState)>>,
    pub stats: RwSignal<Stats>,
    /// The latest model run: its role and its time in the worker, ms (the experiments listen).
    pub last_model_run: RwSignal<Option<(Role, f64)>>,
    pub running: RwSignal<bool>,
    pub show_backprojection: RwSignal<bool>,
    pub settings: RwSignal<TrackSettings>,
    /// An experiment wants the person detector on every frame its worker is free for (its reference:
    /// `Stats::track_on_person`); the track takes these answers too (one that finds nobody on it restarts it).
    pub reference_detections: RwSignal<bool>,
    /// A problem with the frames or the worker, for people.
    pub problem: RwSignal<Option<String>>,
}

impl Vision {
    pub fn new() -> Self {
        Self {
            frame: RwSignal::new(0),
            media_time: RwSignal::new(None),
            size: RwSignal::new((0, 0)),
            track: RwSignal::new(None),
            people: RwSignal::new(Vec::new()),
            objects: RwSignal::new(Vec::new()),
            labels: RwSignal::new(Vec::new()),
            models: RwSignal::new(Role::ALL.map(|r| (r, ModelState::Compiling)).to_vec()),
            stats: RwSignal::new(Stats::default()),
            last_model_run: RwSignal::new(None),
            running: RwSignal::new(true),
            show_backprojection: RwSignal::new(false),
            settings: RwSignal::new(TrackSettings::default()),
            reference_detections: RwSignal::new(false),
            problem: RwSignal::new(None),
        }
    }

    pub fn set_model(&self, role: Role, state: ModelState) {
        self.models.update(|models| {
            if let Some(entry) = models.iter_mut().find(|(r, _)| *r == role) {
                entry.1 = state;
            }
        });
    }

    pub fn model_ready(&self, role: Role) -> bool {
        self.models.with_untracked(|m| {
            m.iter()
                .any(|(r, s)| *r == role && matches!(s, ModelState::Ready { .. }))
        })
    }
}
