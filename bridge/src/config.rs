//! Sensor configuration from the command line and the geometry file, checked once at start-up.

use std::path::Path;

use anyhow::{Context, Result, bail};
use cobotsense_core::pipeline::Pipeline;
use cobotsense_core::ultrasonic::sonar::{ErrorBudget, Mode, SonarGeometry};
use cobotsense_core::ultrasonic::tof::{Layout, TofGeometry};

use crate::cli::{HcMode, SensorArgs};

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
        let mode = match args.hcsr04_mode {
            HcMode::Monostatic => Mode::Monostatic,
            HcMode::Bistatic => Mode::Bistatic,
        };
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
                mode,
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
