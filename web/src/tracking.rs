//! The page's person track (seed 002): CAMShift per frame, started and restarted by the person
//! detector. Asks for a detection when there is no track, when it is lost or its quality drops, and
//! every few seconds to correct drift; a detection restarts the track only when the track has lost its
//! person. Plain state (no browser APIs), tested natively.

use cobotsense_core::models::Detection;
use cobotsense_core::vision::{
    CamShift, ColorFrame, HsvMask, Rect, StageTimes, TermCriteria, TrackStep, Tracker, TrackerConfig,
    VisionError,
};
use serde::Serialize;

/// The user's CAMShift parameters (the controls), defaults as OpenCV's camshift sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackSettings {
    pub bins: usize,
    pub s_min: u8,
    pub v_min: u8,
    pub v_max: u8,
    pub max_iter: u32,
    pub eps_px: f64,
    /// Person detector score threshold.
    pub threshold: f32,
}

impl Default for TrackSettings {
    fn default() -> Self {
        Self {
            bins: 16,
            s_min: 60,
            v_min: 32,
            v_max: 255,
            max_iter: 10,
            eps_px: 1.0,
            threshold: 0.5,
        }
    }
}

impl TrackSettings {
    pub fn config(&self) -> Result<TrackerConfig, VisionError> {
        Ok(TrackerConfig {
            bins: self.bins,
            mask: HsvMask::new(self.s_min, self.v_min, self.v_max)?,
            criteria: TermCriteria::new(Some(self.max_iter), Some(self.eps_px))?,
            ..TrackerConfig::default()
        })
    }
}

/// Re-detect this often even when the track looks fine (drift is silent), s.
pub const REDETECT_EVERY_S: f64 = 2.0;
/// Below this quality the track asks for a detection (it is flagged lost further down).
pub const DOUBTFUL_QUALITY: f32 = 0.5;

/// The track as the page shows it and the test hook reports it (frame pixels).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TrackView {
    /// The CAMShift search window.
    pub x: i32,
    pub y: i32,
    pub w: i32,
    pub h: i32,
    /// The rotated rect (ellipse) around the target; absent when the step found no mass.
    pub cx: Option<f32>,
    pub cy: Option<f32>,
    pub rw: Option<f32>,
    pub rh: Option<f32>,
    pub angle: Option<f32>,
    pub quality: f32,
    pub lost: bool,
    /// "detector" or "hand": what started the track.
    pub started_by: &'static str,
}

impl TrackView {
    /// The CAMShift search window as a rect.
    pub fn window(&self) -> Rect {
        Rect::new(self.x, self.y, self.w, self.h)
    }
}

/// How a track was started.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Start {
    Detector,
    Hand,
}

/// The running track and what started it.
#[derive(Debug)]
struct ActiveTrack {
    tracker: Tracker,
    start: Start,
}

/// The track and when to ask the detector.
#[derive(Debug, Default)]
pub struct Supervisor {
    track: Option<ActiveTrack>,
    last: Option<TrackStep>,
    last_detection_s: Option<f64>,
}

impl Supervisor {
    /// Steps the track into `frame` (if there is one): the view and the stage times. `whole_probability`:
    /// back-project the whole frame (it is shown), not only around the search.
    pub fn step(
        &mut self,
        frame: &impl ColorFrame,
        whole_probability: bool,
        now_ms: impl Fn() -> f64,
    ) -> Result<Option<(TrackView, StageTimes)>, VisionError> {
        let Some(ActiveTrack { tracker, start }) = &mut self.track else {
            return Ok(None);
        };
        tracker.set_whole_probability(whole_probability);
        let (step, times) = tracker.step_timed(frame, now_ms)?;
        self.last = Some(step);
        Ok(Some((view(&step, *start), times)))
    }

    /// Whether a person detection is wanted now (`t_s`: page time, s).
    pub fn wants_detection(&self, t_s: f64) -> bool {
        let due = self
            .last_detection_s
            .is_none_or(|at| t_s - at >= REDETECT_EVERY_S);
        match (&self.track, &self.last) {
            (None, _) | (Some(_), None) => true,
            (Some(track), Some(step)) if track.start == Start::Hand => step.lost,
            (Some(_), Some(step)) => due || in_doubt(step),
        }
    }

    /// The detector's people for a recent frame; `frame` is the current one (histograms come from it).
    /// Starts a track when there is none or it is lost or doubtful, or when no person overlaps it.
    pub fn on_people(
        &mut self,
        frame: &impl ColorFrame,
        people: &[Detection],
        settings: &TrackSettings,
        t_s: f64,
    ) -> Result<(), VisionError> {
        self.last_detection_s = Some(t_s);
        let current = self.track.as_ref().map(|track| track.tracker.window());
        let lost = self.last.is_some_and(|s| s.lost);
        // A hand track is the user's: only its loss hands it back to the detector.
        if self
            .track
            .as_ref()
            .is_some_and(|track| track.start == Start::Hand)
            && !lost
        {
            return Ok(());
        }
        let healthy = self.last.is_some_and(|s| !in_doubt(&s));
        if let Some(window) = current.filter(|_| healthy)
            && people.iter().any(|p| p.rect().intersect(window).area_px() > 0)
        {
            return Ok(());
        }
        // The person overlapping the old window most, else the most confident one.
        let best = people
            .iter()
            .max_by(|a, b| {
                let overlap = |d: &Detection| current.map_or(0.0, |w| d.rect().iou(w));
                overlap(a)
                    .total_cmp(&overlap(b))
                    .then(a.score.total_cmp(&b.score))
            })
            .filter(|d| d.score > settings.threshold);
        match best {
            Some(person) => self.start(frame, person.torso(), Start::Detector, settings),
            None if lost => {
                self.stop();
                Ok(())
            }
            None => Ok(()),
        }
    }

    /// Starts a track at `window` in `frame` (a hand-drawn box, or a detection's torso).
    pub fn start(
        &mut self,
        frame: &impl ColorFrame,
        window: Rect,
        start: Start,
        settings: &TrackSettings,
    ) -> Result<(), VisionError> {
        let tracker = Tracker::start(frame, window, settings.config()?)?;
        self.track = Some(ActiveTrack { tracker, start });
        self.last = None;
        Ok(())
    }

    /// Restarts the current track with new settings, from its current window.
    pub fn retune(&mut self, frame: &impl ColorFrame, settings: &TrackSettings) -> Result<(), VisionError> {
        if let Some(track) = &self.track {
            let (window, start) = (track.tracker.window(), track.start);
            self.start(frame, window, start, settings)?;
        }
        Ok(())
    }

    pub fn stop(&mut self) {
        self.track = None;
        self.last = None;
    }

    /// The last back-projection (for display), when tracking.
    pub fn probability(&self) -> Option<&cobotsense_core::vision::Plane> {
        self.track.as_ref().map(|track| track.tracker.probability())
    }
}

/// Lost, or not sure it still holds the target: the detector should look.
fn in_doubt(step: &TrackStep) -> bool {
    step.lost || step.quality.score < DOUBTFUL_QUALITY
}

fn view(step: &TrackStep, start: Start) -> TrackView {
    let window = step.shift.window();
    let rect = match step.shift {
        CamShift::Found { rect, .. } => Some(rect),
        CamShift::Lost { .. } => None,
    };
    TrackView {
        x: window.x,
        y: window.y,
        w: window.width,
        h: window.height,
        cx: rect.map(|r| r.center_x),
        cy: rect.map(|r| r.center_y),
        rw: rect.map(|r| r.width),
        rh: rect.map(|r| r.height),
        angle: rect.map(|r| r.angle_deg),
        quality: step.quality.score,
        lost: step.lost,
        started_by: match start {
            Start::Detector => "detector",
            Start::Hand => "hand",
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use cobotsense_core::vision::{PackedFrame, PixelFormat};

    /// A 160x120 grey frame with a red 20x40 block at (x, 40).
    fn frame_with_block(x: usize) -> Vec<u8> {
        let mut rgb = vec![128u8; 160 * 120 * 3];
        for y in 40..80 {
            for col in x..x + 20 {
                rgb[(y * 160 + col) * 3..][..3].copy_from_slice(&[220, 30, 30]);
            }
        }
        rgb
    }

    fn person(x: f32) -> Detection {
        Detection {
            label: "person".into(),
            class_id: 1,
            score: 0.9,
            box_xyxy_px: [x - 10.0, 30.0, x + 30.0, 90.0],
        }
    }

    #[test]
    fn a_detection_starts_the_track_which_follows_and_is_kept_while_good() {
        let settings = TrackSettings::default();
        let mut supervisor = Supervisor::default();
        assert!(supervisor.wants_detection(0.0));
        let pixels = frame_with_block(40);
        let frame = PackedFrame::new(160, 120, PixelFormat::Rgb, &pixels).unwrap();
        assert!(supervisor.step(&frame, false, || 0.0).unwrap().is_none());
        supervisor
            .on_people(&frame, &[person(40.0)], &settings, 0.0)
            .unwrap();
        let (view, _) = supervisor.step(&frame, false, || 0.0).unwrap().unwrap();
        assert_eq!(view.started_by, "detector");
        assert!(!view.lost);
        assert!(!supervisor.wants_detection(1.0), "good track, detection not due");
        assert!(supervisor.wants_detection(2.5), "due after {REDETECT_EVERY_S} s");
        for (n, x) in (44..=64).step_by(4).enumerate() {
            let pixels = frame_with_block(x);
            let frame = PackedFrame::new(160, 120, PixelFormat::Rgb, &pixels).unwrap();
            let (view, _) = supervisor.step(&frame, false, || 0.0).unwrap().unwrap();
            let cx = view.cx.unwrap();
            assert!(
                (cx - (x as f32 + 10.0)).abs() < 3.0,
                "step {n}: centre {cx} vs block {x}"
            );
        }
        // A detection that agrees with the track keeps it (no restart: same window afterwards).
        let pixels = frame_with_block(64);
        let frame = PackedFrame::new(160, 120, PixelFormat::Rgb, &pixels).unwrap();
        let before = supervisor.track.as_ref().unwrap().tracker.window();
        supervisor
            .on_people(&frame, &[person(64.0)], &settings, 4.0)
            .unwrap();
        assert_eq!(supervisor.track.as_ref().unwrap().tracker.window(), before);
    }

    #[test]
    fn a_lost_track_wants_a_detection_and_a_hand_track_ignores_the_detector() {
        let settings = TrackSettings::default();
        let mut supervisor = Supervisor::default();
        let pixels = frame_with_block(40);
        let frame = PackedFrame::new(160, 120, PixelFormat::Rgb, &pixels).unwrap();
        supervisor
            .start(&frame, Rect::new(40, 40, 20, 40), Start::Hand, &settings)
            .unwrap();
        supervisor.step(&frame, false, || 0.0).unwrap();
        assert!(!supervisor.wants_detection(10.0), "hand track in good shape");
        supervisor
            .on_people(&frame, &[person(120.0)], &settings, 10.0)
            .unwrap();
        assert_eq!(supervisor.track.as_ref().unwrap().start, Start::Hand);
        // The block disappears: lost, and a detection is wanted.
        let grey = vec![128u8; 160 * 120 * 3];
        let empty = PackedFrame::new(160, 120, PixelFormat::Rgb, &grey).unwrap();
        let (view, _) = supervisor.step(&empty, false, || 0.0).unwrap().unwrap();
        assert!(view.lost);
        assert!(supervisor.wants_detection(10.1));
        supervisor.on_people(&empty, &[], &settings, 10.2).unwrap();
        assert!(
            supervisor.step(&empty, false, || 0.0).unwrap().is_none(),
            "no person: no track"
        );
    }
}
