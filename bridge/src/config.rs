//! Sensor configuration: the flags every sensor command shares (`bridge`, `sonar`, `pose`,
//! `experiment`) and the geometry files they name, checked once at start-up.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use cobotsense_core::pipeline::Pipeline;
use cobotsense_core::ultrasonic::sonar::{ErrorBudget, Mode, SonarGeometry};
use cobotsense_core::ultrasonic::tof::{Layout, TofGeometry};

use clap::Args;
use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};

/// `--hcsr04-mode`'s values: core's `Mode` names, each with what it means for the wiring.
fn hcsr04_modes() -> impl TypedValueParser<Value = Mode> {
    let help = |mode: Mode| match mode {
        Mode::Monostatic => "Each sensor pings and hears its own echo",
        Mode::Bistatic => "Sensor 2's TRIG is blocked: it only hears sensor 1's burst",
    };
    PossibleValuesParser::new(Mode::ALL.map(|mode| PossibleValue::new(mode.name()).help(help(mode))))
        .try_map(|name| name.parse::<Mode>())
}

/// Sensor geometry shared by the bridge and the offline tools.
#[derive(Debug, Args)]
pub struct SensorArgs {
    /// Wiring of the HC-SR04 pair.
    // `--mode` is how the ultrasonic issue spells it for `sonar`, `--hcsr04-mode` how the bridge's flags do
    // (docs/cli.md): one flag, both names, on every subcommand.
    #[arg(
        long = "hcsr04-mode",
        visible_alias = "mode",
        value_name = "MODE",
        value_parser = hcsr04_modes(),
        default_value = "monostatic"
    )]
    pub hcsr04_mode: Mode,
    /// Distance between the two HC-SR04 sensors, m.
    #[arg(long, default_value_t = 0.2)]
    pub baseline_m: f64,
    /// What the HC-SR04 echoes come from: `point` (poles, arms, people, edges: both ranges end at
    /// one point) or `plane` (a plate, wall or box side wider than the beams: each sensor hears its
    /// perpendicular). A flat plate read as a point is 17 mm short at 0.3 m (docs/ultrasonic.md).
    #[arg(long, value_name = "point|plane", default_value = "point")]
    pub target: cobotsense_core::ultrasonic::sonar::Target,
    /// HC-SR04 pair's ΔD error budget (JSON, e.g. {"timing_us": 2}; fields not given keep their
    /// defaults; see docs/ultrasonic.md).
    #[arg(long, value_name = "FILE")]
    pub error_budget: Option<PathBuf>,
    /// TOF board geometry, dead times and mounting transforms (JSON; see docs/ultrasonic.md).
    #[arg(long, value_name = "FILE")]
    pub geometry: Option<PathBuf>,
}

pub struct SensorConfig {
    pub sonar: SonarGeometry,
    pub budget: ErrorBudget,
    pub tof: Layout,
}

impl SensorConfig {
    pub fn from_args(args: &SensorArgs) -> Result<Self> {
        if !(args.baseline_m.is_finite() && args.baseline_m > 0.0) {
            bail!(
                "--baseline-m must be a positive number of metres, got {}",
                args.baseline_m
            );
        }
        let geometry = match &args.geometry {
            Some(path) => {
                TofGeometry::from_json(&read(path)?).with_context(|| format!("in {}", path.display()))?
            }
            None => TofGeometry::default(),
        };
        let budget = match &args.error_budget {
            Some(path) => {
                ErrorBudget::from_json(&read(path)?).with_context(|| format!("in {}", path.display()))?
            }
            None => ErrorBudget::default(),
        };
        let tof = geometry.layout().context("TOF board geometry")?;
        Ok(Self {
            sonar: SonarGeometry {
                mode: args.hcsr04_mode,
                target: args.target,
                baseline_m: args.baseline_m,
                ..SonarGeometry::default()
            },
            budget,
            tof,
        })
    }

    pub fn pipeline(&self) -> Pipeline {
        Pipeline::new(self.sonar, self.budget, self.tof.clone(), true)
    }
}

fn read(path: &Path) -> Result<String> {
    std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))
}
