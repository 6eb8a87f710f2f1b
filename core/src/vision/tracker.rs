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
//! [`TrackQuality::score`] multiplies two ratios against the first step (the target itself):
//! - fill: the mean back-projection inside the window relative to the first step's. Loss and occlusion
//!   make it fall; it is capped at 1.
//! - mass: the first step's back-projection sum over the current one, capped at 1. Drift makes the window
//!   swell and gather more target-coloured mass than the person had, so this falls as the window grows.
//!
//! The mass factor also falls when the person walks toward the camera and really grows in the image: a
//! low score means "re-detect to confirm", not "wrong". [`TrackStep::lost`] is set when CAMShift found no
//! mass at all or the score is below [`TrackerConfig::lost_below`].

use super::{
    CamShift, ColorFrame, HsvImage, HsvMask, HueHistogram, HueLut, Plane, Rect, TermCriteria, VisionError,
    back_project_frame, cam_shift, to_hsv,
};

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
}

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

    /// The last step's masked back-projection (for display).
    pub fn probability(&self) -> &Plane {
        &self.prob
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
        let started = now_ms();
        back_project_frame(frame, &self.lut, self.config.mask, &mut self.prob);
        let projected = now_ms();
        let shift = cam_shift(&self.prob, self.window, self.config.criteria)?;
        self.window = shift.window();
        let mass = self.prob.sum_in(self.window);
        let quality = self.quality(mass);
        let lost = matches!(shift, CamShift::Lost { .. }) || quality.score < self.config.lost_below;
        let times = StageTimes {
            backproject_ms: projected - started,
            camshift_ms: now_ms() - projected,
        };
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

    fn quality(&mut self, mass: u64) -> TrackQuality {
        let mass = mass as f64;
        let area = self.window.area_px() as f64;
        let fill = if area > 0.0 { mass / (255.0 * area) } else { 0.0 };
        if mass > 0.0 && self.reference.is_none() {
            self.reference = Some(Reference { fill, mass });
        }
        let Some(reference) = self.reference.filter(|_| mass > 0.0) else {
            return TrackQuality {
                score: 0.0,
                fill: fill as f32,
                mass_ratio: 0.0,
            };
        };
        let score = (fill / reference.fill).min(1.0) * (reference.mass / mass).min(1.0);
        TrackQuality {
            score: score as f32,
            fill: fill as f32,
            mass_ratio: (mass / reference.mass) as f32,
        }
    }
}
