//! The safety view's inputs from what the page already has: the sonar's latest sample (the pair sits at
//! the robot base, docs/safety.md) and the tracked person's distance from the camera (person height in
//! pixels: the last person box, scaled with the track's size since). Plain state, tested natively.

use cobotsense_core::models::Detection;
use cobotsense_core::protocol::Hcsr04Sample;
use cobotsense_core::safety::{
    Decision, InputKind, PERSON_HEIGHT_M, RangeInput, SafetyConfig, ZoneMonitor, focal_px_from_hfov,
    person_distance_m,
};

use crate::tracking::TrackView;

/// HC-SR04 range: no echo means nothing in the beam closer than this, m.
pub const SONAR_RANGE_M: f64 = 4.0;
/// Uncertainty given to a single-sensor reading (no pair fix, so no ΔD), m.
const SINGLE_ECHO_UNCERTAINTY_M: f64 = 0.01;
/// Webcams do not report intrinsics: assumed horizontal field of view, degrees.
pub const CAMERA_HFOV_DEG: f64 = 60.0;

/// The sonar sample as a range reading taken at `at_s` (page clock).
pub fn sonar_input(sample: &Hcsr04Sample, at_s: f64) -> RangeInput {
    let reading = |distance_m, uncertainty_m, clear| RangeInput {
        kind: InputKind::Sonar,
        distance_m,
        uncertainty_m,
        at_s,
        clear,
    };
    if let (true, true, Some(d), Some(e)) = (
        sample.valid,
        sample.in_beam,
        sample.distance_m,
        sample.distance_err_m,
    ) {
        return reading(d, e, false);
    }
    // No pair fix (one echo, or a fix outside the beams): the nearest echo is the conservative reading.
    let nearest = [sample.d1_m, sample.d2_m]
        .into_iter()
        .flatten()
        .filter(|d| d.is_finite() && *d > 0.0)
        .min_by(f64::total_cmp);
    match nearest {
        Some(d) => reading(d, SINGLE_ECHO_UNCERTAINTY_M, false),
        None => reading(SONAR_RANGE_M, 0.0, true),
    }
}

/// The last person box: its height, px, and when it came, s.
#[derive(Debug, Clone, Copy, PartialEq)]
struct PersonBox {
    height_px: f64,
    at_s: f64,
}

/// The person's height in pixels, followed between detections by the track's size.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CameraRange {
    person_box: Option<PersonBox>,
    /// The track's rotated-rect height when that box came (the scale reference), px.
    track_h_at_box: Option<f64>,
}

fn track_height(track: Option<&TrackView>) -> Option<f64> {
    track
        .filter(|t| !t.lost)
        .and_then(|t| Some(f64::from(t.rw?.max(t.rh?))))
        .filter(|h| *h > 0.0)
}

impl CameraRange {
    /// New detections: the tallest person box is the reference from now on.
    pub fn on_people(&mut self, people: &[Detection], at_s: f64) {
        let tallest = people
            .iter()
            .map(|d| f64::from(d.box_xyxy_px[3] - d.box_xyxy_px[1]))
            .filter(|h| *h > 0.0)
            .max_by(f64::total_cmp);
        if let Some(h) = tallest {
            self.person_box = Some(PersonBox { height_px: h, at_s });
            self.track_h_at_box = None;
        }
    }

    /// The camera's reading at `now_s`: from the track when there is one, else from a fresh box.
    pub fn input(
        &mut self,
        track: Option<&TrackView>,
        frame_width_px: u32,
        now_s: f64,
        config: &SafetyConfig,
    ) -> Option<RangeInput> {
        let person = self.person_box?;
        let track_h = track_height(track);
        if self.track_h_at_box.is_none() {
            self.track_h_at_box = track_h;
        }
        let (height_px, at_s) = match (track_h, self.track_h_at_box) {
            (Some(now_h), Some(ref_h)) => (person.height_px * now_h / ref_h, now_s),
            _ => (person.height_px, person.at_s),
        };
        let focal = focal_px_from_hfov(f64::from(frame_width_px), CAMERA_HFOV_DEG);
        let distance_m = person_distance_m(height_px, focal, PERSON_HEIGHT_M)?;
        Some(RangeInput {
            kind: InputKind::Camera,
            distance_m,
            uncertainty_m: config.camera_rel_uncertainty.max(0.0) * distance_m,
            at_s,
            clear: false,
        })
    }
}

/// The monitor and what it last decided.
#[derive(Debug, Clone)]
pub struct SafetyState {
    pub monitor: ZoneMonitor,
    pub decision: Option<Decision>,
    pub camera: CameraRange,
    /// The latest sonar reading and the page time it arrived.
    pub sonar: Option<RangeInput>,
    pub camera_input: Option<RangeInput>,
}

impl Default for SafetyState {
    fn default() -> Self {
        Self {
            monitor: ZoneMonitor::new(SafetyConfig::default()),
            decision: None,
            camera: CameraRange::default(),
            sonar: None,
            camera_input: None,
        }
    }
}

impl SafetyState {
    pub fn on_sonar(&mut self, sample: &Hcsr04Sample, now_s: f64) {
        self.sonar = Some(sonar_input(sample, now_s));
    }

    pub fn on_frame(&mut self, track: Option<&TrackView>, frame_width_px: u32, now_s: f64) {
        let config = self.monitor.config;
        self.camera_input = self.camera.input(track, frame_width_px, now_s, &config);
    }

    /// Decides the zone now from the latest readings.
    pub fn decide(&mut self, now_s: f64) -> &Decision {
        let inputs: Vec<RangeInput> = self.sonar.iter().chain(&self.camera_input).copied().collect();
        self.decision.insert(self.monitor.update(now_s, &inputs))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use cobotsense_core::safety::Zone;

    fn sample(valid: bool, in_beam: bool, d: [Option<f64>; 2]) -> Hcsr04Sample {
        Hcsr04Sample {
            seq: Some(1),
            t_ns: 0,
            t1_us: None,
            t2_us: None,
            temp_c: None,
            temp_assumed: true,
            d1_m: d[0],
            d2_m: d[1],
            x_m: None,
            y_m: None,
            distance_m: Some(0.8),
            distance_err_m: Some(0.004),
            valid,
            in_beam,
            problem: None,
            problem_code: None,
            truth: None,
            cell: None,
        }
    }

    #[test]
    fn sonar_samples_become_readings() {
        // (valid, in beam, d1, d2) -> (distance, clear)
        let table = [
            (true, true, [Some(0.8), Some(0.8)], 0.8, false),
            (true, false, [Some(0.7), Some(0.9)], 0.7, false),
            (false, true, [None, Some(0.6)], 0.6, false),
            (false, false, [None, None], SONAR_RANGE_M, true),
        ];
        for (valid, in_beam, d, distance, clear) in table {
            let input = sonar_input(&sample(valid, in_beam, d), 1.0);
            assert_eq!(
                (input.distance_m, input.clear),
                (distance, clear),
                "{valid} {in_beam} {d:?}"
            );
        }
    }

    fn person(height: f32) -> Detection {
        Detection {
            class_id: 1,
            label: "person".into(),
            score: 0.9,
            box_xyxy_px: [100.0, 50.0, 180.0, 50.0 + height],
        }
    }

    fn track(rh: f32, lost: bool) -> TrackView {
        TrackView {
            x: 0,
            y: 0,
            w: 10,
            h: 10,
            cx: Some(0.0),
            cy: Some(0.0),
            rw: Some(rh / 2.0),
            rh: Some(rh),
            angle: Some(0.0),
            quality: 0.9,
            lost,
            started_by: "detector",
        }
    }

    #[test]
    fn the_camera_follows_the_track_between_detections() {
        let config = SafetyConfig::default();
        let mut range = CameraRange::default();
        assert_eq!(range.input(None, 640, 0.0, &config), None);
        range.on_people(&[person(200.0), person(340.0)], 1.0);
        let focal = focal_px_from_hfov(640.0, CAMERA_HFOV_DEG);
        let at_box = range
            .input(Some(&track(100.0, false)), 640, 1.0, &config)
            .unwrap();
        assert!((at_box.distance_m - focal * 1.7 / 340.0).abs() < 1e-9);
        // The track grew by half: the person came closer by a third.
        let closer = range
            .input(Some(&track(150.0, false)), 640, 2.0, &config)
            .unwrap();
        assert!((closer.distance_m - at_box.distance_m / 1.5).abs() < 1e-9);
        assert_eq!(closer.at_s, 2.0);
        // Track lost: the box is the reading, as old as the box.
        let lost = range.input(Some(&track(150.0, true)), 640, 3.0, &config).unwrap();
        assert_eq!(lost.at_s, 1.0);
    }

    #[test]
    fn the_state_decides_from_both_inputs() {
        let mut state = SafetyState::default();
        let at_0_8 = sample(true, true, [Some(0.8), Some(0.8)]);
        state.on_sonar(&at_0_8, 0.0);
        // One reading: no speed yet, ISO 13855's 1.6 m/s puts 0.8 m inside the protective distance.
        let first = state.decide(0.0);
        assert_eq!(first.zone, Zone::ProtectiveStop);
        assert!(first.reason.contains("person speed 1.60 m/s"), "{}", first.reason);
        // Standing still at 0.8 m: the measured speed (0) shrinks S_p to 0.18 m, the warning zone ends
        // at 0.68 m: safe.
        for t in [0.066, 0.133, 0.2] {
            state.on_sonar(&at_0_8, t);
            state.decide(t);
        }
        assert_eq!(state.decide(0.2).zone, Zone::Safe);
        // Two seconds without samples: fail-safe.
        assert_eq!(state.decide(2.2).zone, Zone::ProtectiveStop);
    }
}
