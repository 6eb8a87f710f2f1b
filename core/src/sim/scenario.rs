//! Motion scenarios for the simulator (docs/cli.md): where the sonar's object and the TOF receiver
//! are at a given time or sample.

use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "kebab-case")]
pub enum Scenario {
    /// Held still (sonar 0.5 m ahead; TOF receiver 400 mm ahead, facing).
    Static,
    /// 0.5 m, then 1.0 m after 5 s (seed 000 exp. 2); TOF 400 -> 450 mm.
    Step,
    /// 0.10 m to 1.00 m in 0.10 m steps, `dwell` samples each, then again (seed 000 exp. 1).
    Sweep,
    /// Back and forth: sonar 0.3..1.0 m at 0.2 m/s; TOF ±100 mm along z at `speed_mm_s`.
    Triangle,
    /// A bounded random walk.
    RandomWalk,
}

impl Scenario {
    pub const ALL: [Scenario; 5] = [
        Scenario::Static,
        Scenario::Step,
        Scenario::Sweep,
        Scenario::Triangle,
        Scenario::RandomWalk,
    ];

    /// The name used on the command line and in control messages.
    pub fn name(self) -> &'static str {
        match self {
            Scenario::Static => "static",
            Scenario::Step => "step",
            Scenario::Sweep => "sweep",
            Scenario::Triangle => "triangle",
            Scenario::RandomWalk => "random-walk",
        }
    }
}

impl std::str::FromStr for Scenario {
    type Err = String;

    fn from_str(text: &str) -> Result<Self, String> {
        Scenario::ALL
            .into_iter()
            .find(|s| s.name() == text)
            .ok_or_else(|| {
                let names: Vec<&str> = Scenario::ALL.iter().map(|s| s.name()).collect();
                format!("unknown scenario {text:?} (one of {})", names.join(", "))
            })
    }
}

/// A triangle wave between `low` and `high` moving at `speed` (units per second).
pub fn triangle(t_s: f64, low: f64, high: f64, speed: f64) -> f64 {
    let span = high - low;
    if span <= 0.0 || speed <= 0.0 {
        return low;
    }
    let phase = (t_s * speed / span).rem_euclid(2.0);
    low + span * if phase < 1.0 { phase } else { 2.0 - phase }
}

/// The sweep's level for sample `n`: 0.10, 0.20, ... 1.00 (scaled by the caller), `dwell` samples each.
pub fn sweep_step(n: u64, dwell: u32) -> f64 {
    let step = (n / u64::from(dwell.max(1))) % 10;
    (step + 1) as f64 / 10.0
}
