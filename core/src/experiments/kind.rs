//! Which of the seeds' sensor experiments: its name (files, `cobotsense experiment`, the page), the
//! simulator scenario it runs on, how long the timed ones take, and what a user does on real hardware.

use crate::sim::Scenario;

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
}

impl Kind {
    pub const ALL: [Kind; 4] = [
        Kind::SonarAccuracy,
        Kind::SonarStep,
        Kind::TofStaticNoise,
        Kind::TofSawtooth,
    ];

    /// The name used for files, by `cobotsense experiment` and by the page.
    pub fn name(self) -> &'static str {
        match self {
            Kind::SonarAccuracy => "sonar-accuracy",
            Kind::SonarStep => "sonar-step",
            Kind::TofStaticNoise => "tof-static-noise",
            Kind::TofSawtooth => "tof-sawtooth",
        }
    }

    pub fn title(self) -> &'static str {
        match self {
            Kind::SonarAccuracy => "Seed 000 exp. 1: accuracy at 10-100 cm (Fig. 3)",
            Kind::SonarStep => "Seed 000 exp. 2: step response and update time (Fig. 4)",
            Kind::TofStaticNoise => "Seed 003: static noise of X, Y, Z (Fig. 8)",
            Kind::TofSawtooth => "Seed 003: triangle motion, measured vs true z (Fig. 6)",
        }
    }

    pub fn from_name(name: &str) -> Option<Kind> {
        Kind::ALL.into_iter().find(|k| k.name() == name)
    }

    /// The simulator scenario the unattended run switches to.
    pub fn scenario(self) -> Scenario {
        match self {
            Kind::SonarAccuracy => Scenario::Sweep,
            Kind::SonarStep => Scenario::Step,
            Kind::TofStaticNoise => Scenario::Static,
            Kind::TofSawtooth => Scenario::Triangle,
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
                 \"moved\" at that moment.",
            ),
            Kind::TofStaticNoise => Some("Keep the receiver board still for 10 s."),
            Kind::TofSawtooth => None,
        }
    }
}
