//! Which of the seeds' experiments: its name (files, `cobotsense experiment`, the page), where it runs (the
//! page, the CLI or both), the simulator scenario a sensor experiment runs on, how long the timed ones take,
//! and what a user does on real hardware.

use crate::sim::{Scenario, SimConfig};

/// Seconds of samples the TOF static-noise run takes (seed 003 Fig. 8: 10 s).
pub const STATIC_NOISE_S: f64 = 10.0;
/// Seconds of the triangle motion the sawtooth run records.
pub const SAWTOOTH_S: f64 = 12.0;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    SonarAccuracy,
    SonarStep,
    TofStaticNoise,
    TofSawtooth,
    TofLinearity,
    TofFov,
    TofHistogram,
    /// Seed 004 Table 1: the 3D view driven at several input frame rates (the page only: it needs the
    /// renderer).
    CloudRates,
    /// Seed 002 Table 1: CAMShift person tracking, time per frame, window and accuracy per run (camera
    /// frames and the person detector: the page, or `cobotsense experiment tracking-table --y4m`).
    TrackingTable,
    /// Seed 004 Table 2: photos re-exposed from 100 to 1500 lux, the classifier's and the person
    /// detector's answers per level (a folder of photos: the CLI only).
    Lighting,
}

/// Where an experiment can run: what it needs decides.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Venue {
    /// The page and `cobotsense experiment`.
    Both,
    /// The page only (it needs the 3D view's renderer).
    Page,
    /// `cobotsense experiment` only (it needs files: a folder of photos).
    Cli,
}

impl Kind {
    pub(crate) const ALL: [Kind; 10] = [
        Kind::SonarAccuracy,
        Kind::SonarStep,
        Kind::TofStaticNoise,
        Kind::TofSawtooth,
        Kind::TofLinearity,
        Kind::TofFov,
        Kind::TofHistogram,
        Kind::Lighting,
        Kind::CloudRates,
        Kind::TrackingTable,
    ];

    pub fn venue(self) -> Venue {
        match self {
            Kind::CloudRates => Venue::Page,
            Kind::Lighting => Venue::Cli,
            _ => Venue::Both,
        }
    }

    /// The experiments the page offers.
    pub fn in_page() -> impl Iterator<Item = Kind> {
        Kind::ALL.into_iter().filter(|k| k.venue() != Venue::Cli)
    }

    /// The experiments `cobotsense experiment` runs.
    pub fn in_cli() -> impl Iterator<Item = Kind> {
        Kind::ALL.into_iter().filter(|k| k.venue() != Venue::Page)
    }

    /// The name used for files, by `cobotsense experiment` and by the page.
    pub fn name(self) -> &'static str {
        match self {
            Kind::SonarAccuracy => "sonar-accuracy",
            Kind::SonarStep => "sonar-step",
            Kind::TofStaticNoise => "tof-static-noise",
            Kind::TofSawtooth => "tof-sawtooth",
            Kind::TofLinearity => "tof-linearity",
            Kind::TofFov => "tof-fov",
            Kind::TofHistogram => "tof-histogram",
            Kind::CloudRates => "cloud-rates",
            Kind::TrackingTable => "tracking-table",
            Kind::Lighting => "lighting",
        }
    }

    pub fn title(self) -> &'static str {
        match self {
            Kind::SonarAccuracy => "Seed 000 exp. 1: accuracy at 10-100 cm (Fig. 3)",
            Kind::SonarStep => "Seed 000 exp. 2: step response and update time (Fig. 4)",
            Kind::TofStaticNoise => "Seed 003: static noise of X, Y, Z (Fig. 8)",
            Kind::TofSawtooth => "Seed 003: triangle motion, measured vs true z (Fig. 6)",
            Kind::TofLinearity => "Seed 003: measured vs true distance of one pair, 0-70 cm (Fig. 4)",
            Kind::TofFov => "Seed 003: field of view, widest receiving angle vs distance (Fig. 5)",
            Kind::TofHistogram => "Seed 003: histogram of one pair's distance, 4200 records (Fig. 3a)",
            Kind::CloudRates => {
                "Seed 004 Table 1: point cloud FPS, processing time, refresh delay at 15-50 FPS"
            }
            Kind::TrackingTable => {
                "Seed 002 Table 1: CAMShift person tracking, ms per frame, FPS, window and accuracy per run"
            }
            Kind::Lighting => {
                "Seed 004 Table 2: the models' answers on photos re-exposed from 100 to 1500 lux"
            }
        }
    }

    pub fn from_name(name: &str) -> Option<Kind> {
        Kind::ALL.into_iter().find(|k| k.name() == name)
    }

    /// The simulator scenario the unattended run switches to (`None`: the run uses no sensor).
    pub fn scenario(self) -> Option<Scenario> {
        match self {
            Kind::SonarAccuracy => Some(Scenario::Sweep),
            Kind::SonarStep => Some(Scenario::Step),
            Kind::TofStaticNoise => Some(Scenario::Static),
            Kind::TofSawtooth => Some(Scenario::Triangle),
            Kind::TofLinearity => Some(Scenario::AxialSweep),
            Kind::TofFov => Some(Scenario::LateralSweep),
            Kind::TofHistogram => Some(Scenario::Static),
            Kind::CloudRates | Kind::TrackingTable | Kind::Lighting => None,
        }
    }

    /// The simulator settings of the unattended run with `seed`: both boards on `scenario()` (`static`
    /// for a run that uses no sensor), the rest as default.
    pub fn sim_config(self, seed: u64) -> SimConfig {
        let scenario = self.scenario().unwrap_or(Scenario::Static);
        SimConfig {
            seed,
            sonar_scenario: scenario,
            tof_scenario: scenario,
            ..SimConfig::default()
        }
    }

    /// What a user does with real hardware (`None`: the run needs the simulator's ground truth).
    pub fn hardware_instructions(self) -> Option<&'static str> {
        match self {
            Kind::SonarAccuracy => Some(
                "Place a flat object at the distance shown, measured from the pair's midpoint, and press \
                 \"take 10\"; repeat for each distance.",
            ),
            Kind::SonarStep => Some(
                "Hold the object at the first distance; after the run starts, move it to the second and press \
                 \"moved\" when it has arrived (the step is timed from there).",
            ),
            Kind::TofStaticNoise => Some("Keep the receiver board still for 10 s."),
            Kind::TofSawtooth | Kind::TofLinearity | Kind::TofFov => None,
            Kind::TofHistogram => {
                Some("Keep the receiver board still until 4200 records of pair 11 are in (70 s at 60 Hz).")
            }
            Kind::CloudRates => Some(
                "Needs camera frames (the webcam or the demo video) and the 3D view: the view is driven with \
                 the newest frame at 15, 20, 25, 30, 35, 40 and 50 FPS, 3 s each.",
            ),
            Kind::TrackingTable => Some(
                "Needs camera frames (the webcam or the demo video) with a person in view: the live track, \
                 started and restarted by the person detector, is measured in 5 runs of 6 s; accuracy: the \
                 detector looks at every frame it can, and each answer checks the track of the frame it saw.",
            ),
            Kind::Lighting => {
                Some("Runs on a folder of photos: cobotsense experiment lighting --images DIR --out DIR.")
            }
        }
    }
}
