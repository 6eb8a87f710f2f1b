//! Person tracking across frames: CAMShift on the masked hue back-projection, started from a box (the
//! person detector's) and the hue histogram inside it, with a track-quality figure so the app knows when
//! to detect again.
//!
//! # Quality, and how CAMShift fails
//! The back-projection only knows hue, so the window follows whatever has the target's colours. Its
//! typical failure is drift: the person crosses or stands before a background of similar hue (a red wall
//! behind a red jacket), the window's moments take in that background, and because CAMShift sizes the
//! next window from the mass it saw, the window swells onto the background and may stay there when the
//! person walks on. A second failure is loss: the person leaves or is occluded and the window holds
//! little or no target colour.
//!
//! [`TrackQuality::score`] multiplies three factors, against the first step (the target itself) and the
//! start window:
//! - fill: the mean back-projection inside the window relative to the first step's. Loss and occlusion
//!   make it fall; it is capped at 1.
//! - mass: the first step's back-projection sum over the current one, capped at 1. Drift makes the window
//!   swell and gather more target-coloured mass than the person had, so this falls as the window grows.
//!
//! - size: the window's area relative to the start window's, times 4, capped at 1. A third failure is
//!   collapse: the window shrinks onto a few pixels of the target's colours (a patch of a jacket, a far-off
//!   sign) that are dense and light, so fill and mass both look fine; this factor falls once the window is
//!   under a quarter of the area the track started with (a person walking away from the camera halves it).
//!
//! The mass factor also falls when the person walks toward the camera and really grows in the image: a
//! low score means "re-detect to confirm", not "wrong". [`TrackStep::lost`] is set when CAMShift found no
//! mass at all or the score is below [`TrackerConfig::lost_below`].
//!
//! # Only where the search looks
//! CAMShift reads the back-projection only under its search windows. A step therefore back-projects the
//! window grown by [`SEARCH_MARGIN_PX`] on each side, searches, and checks that every pixel the search read
//! (each mean-shift window, the padded moments window, the next window) lies inside that region; when
//! one does not (the target moved far, or the window grew), it back-projects the whole frame and searches
//! again. Either way the answer is the one a whole-frame back-projection gives, bit for bit; a person of
//! 60x120 px in a 640x480 frame costs about a tenth of the frame. [`Tracker::set_whole_probability`] asks
//! for the whole frame every step (to show the back-projection).

use super::{
    CamShift, ColorFrame, HsvImage, HsvMask, HueHistogram, HueLut, Plane, Rect, TermCriteria, VisionError,
    back_project_region, cam_shift::cam_shift_reading, to_hsv,
};

/// How far around the search window a step back-projects (see the module doc): the target may move this
/// far between frames before a step needs the whole frame.
pub(crate) const SEARCH_MARGIN_PX: i32 = 32;

/// The tracking recipe (defaults: OpenCV's camshift sample, as the reference track).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackerConfig {
    /// Hue histogram bins over 0..180.
    pub bins: usize,
    pub mask: HsvMask,
    pub criteria: TermCriteria,
    /// A step whose [`TrackQuality::score`] is below this is flagged lost (0 never, 1 almost always).
    pub lost_below: f32,
}

impl Default for TrackerConfig {
    fn default() -> Self {
        Self {
            bins: 16,
            mask: HsvMask::default(),
            criteria: TermCriteria::default(),
            lost_below: 0.25,
        }
    }
}

/// How much the window still looks like the target (see the module doc).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackQuality {
    /// In 0..=1; 1 = as dense and no more massive than on the first step.
    pub score: f32,
    /// Mean back-projection inside the window, / 255 (0..=1).
    pub fill: f32,
    /// Back-projection sum inside the window relative to the first step's.
    pub mass_ratio: f32,
    /// The window's area relative to the start window's (inside the frame).
    pub area_ratio: f32,
}

/// Below this share of the start window's area the size factor of [`TrackQuality::score`] falls.
const COLLAPSED_BELOW: f64 = 0.25;

/// One frame's result.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackStep {
    pub shift: CamShift,
    /// Sum of the masked back-projection inside the returned window.
    pub mass: u64,
    pub quality: TrackQuality,
    pub lost: bool,
}

/// How long a step's stages took, ms.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct StageTimes {
    pub backproject_ms: f64,
    pub camshift_ms: f64,
}

/// What the first step saw, the yardstick of the quality figure.
#[derive(Debug, Clone, Copy)]
struct Reference {
    fill: f64,
    mass: f64,
}

/// A running track. Buffers are reused from frame to frame: a step allocates nothing.
#[derive(Debug, Clone)]
pub struct Tracker {
    config: TrackerConfig,
    lut: HueLut,
    size: (usize, usize),
    window: Rect,
    prob: Plane,
    reference: Option<Reference>,
    /// Pixels of the start window inside the frame (at least 1), the yardstick of the size factor.
    start_area_px: f64,
    /// Back-project the whole frame every step, not only around the search.
    whole_probability: bool,
}

impl Tracker {
    /// Takes the target's hue histogram from `frame` inside `window` (clipped to the frame). Then call
    /// [`Tracker::step`] on that same frame first, as the reference track does, so the quality
    /// yardstick is the target itself.
    pub fn start(frame: &impl ColorFrame, window: Rect, config: TrackerConfig) -> Result<Self, VisionError> {
        if window.is_empty() {
            return Err(VisionError::EmptyWindow {
                width: window.width,
                height: window.height,
            });
        }
        let (mut hsv, mut mask) = (HsvImage::default(), Plane::default());
        to_hsv(frame, &mut hsv);
        config.mask.apply(&hsv, &mut mask);
        let histogram = HueHistogram::of_window(&hsv, &mask, window, config.bins)?;
        Ok(Self {
            config,
            lut: HueLut::new(&histogram.normalized())?,
            size: (frame.width(), frame.height()),
            window,
            prob: Plane::new(frame.width(), frame.height()),
            reference: None,
            start_area_px: window
                .intersect(Rect::frame(frame.width(), frame.height()))
                .area_px()
                .max(1) as f64,
            whole_probability: false,
        })
    }

    /// The back-projection table built from the start histogram.
    pub fn lut(&self) -> &HueLut {
        &self.lut
    }

    /// Where the next step searches.
    pub fn window(&self) -> Rect {
        self.window
    }

    /// The last step's masked back-projection, for display: current around the search, and everywhere
    /// only after steps with [`Tracker::set_whole_probability`] on (elsewhere it holds older frames').
    pub fn probability(&self) -> &Plane {
        &self.prob
    }

    /// Whether each step back-projects the whole frame (to show it) or only around the search (the
    /// default; the track is the same either way).
    pub fn set_whole_probability(&mut self, whole: bool) {
        self.whole_probability = whole;
    }

    /// Tracks into `frame`, which must have the start frame's size.
    pub fn step(&mut self, frame: &impl ColorFrame) -> Result<TrackStep, VisionError> {
        self.step_timed(frame, || 0.0).map(|(step, _)| step)
    }

    /// [`Tracker::step`], also saying how long its two stages took by `now_ms` (the caller's clock):
    /// HSV + mask + back-projection, then CAMShift.
    pub fn step_timed(
        &mut self,
        frame: &impl ColorFrame,
        now_ms: impl Fn() -> f64,
    ) -> Result<(TrackStep, StageTimes), VisionError> {
        VisionError::check_size(self.size, (frame.width(), frame.height()))?;
        let whole = Rect::frame(frame.width(), frame.height());
        let region = if self.whole_probability {
            whole
        } else {
            self.window.grown(SEARCH_MARGIN_PX, whole)
        };
        let mut times = StageTimes::default();
        let (mut shift, inside) = self.search(frame, region, &now_ms, &mut times)?;
        if !inside {
            // The search read outside the region: the whole frame, and the search again.
            (shift, _) = self.search(frame, whole, &now_ms, &mut times)?;
        }
        self.window = shift.window();
        let mass = self.prob.sum_in(self.window);
        let quality = self.quality(mass);
        let lost = matches!(shift, CamShift::Lost { .. }) || quality.score < self.config.lost_below;
        let step = TrackStep {
            shift,
            mass,
            quality,
            lost,
        };
        Ok((step, times))
    }

    pub fn config(&self) -> &TrackerConfig {
        &self.config
    }

    /// Back-projects `region` and runs CAMShift from the current window, adding the two stages' times
    /// to `times`; true when everything the search read (and the next window) lies inside `region`.
    fn search(
        &mut self,
        frame: &impl ColorFrame,
        region: Rect,
        now_ms: &impl Fn() -> f64,
        times: &mut StageTimes,
    ) -> Result<(CamShift, bool), VisionError> {
        let started = now_ms();
        back_project_region(frame, &self.lut, self.config.mask, &mut self.prob, region);
        let projected = now_ms();
        let (shift, read) = cam_shift_reading(&self.prob, self.window, self.config.criteria)?;
        times.backproject_ms += projected - started;
        times.camshift_ms += now_ms() - projected;
        Ok((shift, region.contains(read.union(shift.window()))))
    }

    fn quality(&mut self, mass: u64) -> TrackQuality {
        let mass = mass as f64;
        let area = self.window.area_px() as f64;
        let fill = if area > 0.0 { mass / (255.0 * area) } else { 0.0 };
        if mass > 0.0 && self.reference.is_none() {
            self.reference = Some(Reference { fill, mass });
        }
        let area_ratio = area / self.start_area_px;
        let Some(reference) = self.reference.filter(|_| mass > 0.0) else {
            return TrackQuality {
                score: 0.0,
                fill: fill as f32,
                mass_ratio: 0.0,
                area_ratio: area_ratio as f32,
            };
        };
        let score = (fill / reference.fill).min(1.0)
            * (reference.mass / mass).min(1.0)
            * (area_ratio / COLLAPSED_BELOW).min(1.0);
        TrackQuality {
            score: score as f32,
            fill: fill as f32,
            mass_ratio: (mass / reference.mass) as f32,
            area_ratio: area_ratio as f32,
        }
    }
}
