//! Seed 003 Fig. 8: the receiver held still; standard deviation of X, Y, Z over the run, on the axis
//! and (on the simulator) at the seed's own Fig. 8 pose, one after the other.

use super::simulated::{SimulatedRun, UnparsedLine};
use super::{Report, STATIC_NOISE_S, Table, mean_std};
use crate::chart::{Chart, Series, Style};
use crate::protocol::TofSample;
use crate::sim::Scenario;

/// What seed 003 measured: std of X, Y, Z, mm.
pub(crate) const SEED_STD_MM: [f64; 3] = [1.10, 0.96, 0.83];
/// The first pose's name (the receiver 400 mm straight ahead, facing; or wherever the user holds it).
pub const ON_AXIS: &str = "on-axis";
/// Seed 003 Fig. 8's pose, (140, 80, 410) mm.
pub const FIG8_POSE: &str = "fig8";

/// One held pose's valid samples.
#[derive(Debug, Clone, PartialEq)]
pub struct HeldPose {
    pub name: &'static str,
    samples: Vec<(f64, [f64; 3])>,
}

impl HeldPose {
    pub fn len(&self) -> usize {
        self.samples.len()
    }

    pub fn is_empty(&self) -> bool {
        self.samples.is_empty()
    }

    /// (mean, std) of X, Y, Z, mm.
    pub fn stats(&self) -> [(f64, f64); 3] {
        [0, 1, 2].map(|a| mean_std(&self.samples.iter().map(|s| s.1[a]).collect::<Vec<_>>()))
    }

    fn summary(&self) -> String {
        let [x, y, z] = self.stats();
        format!(
            "std X {:.2} mm, Y {:.2} mm, Z {:.2} mm over {} samples",
            x.1,
            y.1,
            z.1,
            self.len()
        )
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct TofStaticNoise {
    poses: Vec<HeldPose>,
}

impl Default for TofStaticNoise {
    fn default() -> Self {
        Self {
            poses: vec![HeldPose {
                name: ON_AXIS,
                samples: Vec::new(),
            }],
        }
    }
}

impl TofStaticNoise {
    /// Adds the sample seen at `t_s` to the pose held now; invalid poses are left out.
    pub fn push(&mut self, t_s: f64, sample: &TofSample) {
        if let (true, Some(xyz), Some(pose)) = (sample.valid, sample.xyz_mm, self.poses.last_mut()) {
            pose.samples.push((t_s, xyz));
        }
    }

    /// The next samples are of another held pose, `name`.
    pub(crate) fn hold(&mut self, name: &'static str) {
        self.poses.push(HeldPose {
            name,
            samples: Vec::new(),
        });
    }

    pub fn poses(&self) -> &[HeldPose] {
        &self.poses
    }

    /// Valid samples over every pose.
    pub fn len(&self) -> usize {
        self.poses.iter().map(HeldPose::len).sum()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    pub fn report(&self) -> Report {
        let mut table = Table::new(&["t_s", "x_mm", "y_mm", "z_mm", "pose"]);
        let mut series = Vec::new();
        for (p, pose) in self.poses.iter().enumerate() {
            for (t_s, xyz) in &pose.samples {
                table.push(vec![
                    t_s.to_string(),
                    xyz[0].to_string(),
                    xyz[1].to_string(),
                    xyz[2].to_string(),
                    pose.name.to_owned(),
                ]);
            }
            let stats = pose.stats();
            series.extend(["X", "Y", "Z"].iter().enumerate().map(|(a, axis)| {
                Series {
                    name: format!("{axis} ({}) - mean, std {:.2} mm", pose.name, stats[a].1),
                    style: Style::Line,
                    // Shifted apart for clarity, as in the seed's figure.
                    points: pose
                        .samples
                        .iter()
                        .map(|s| {
                            (
                                s.0,
                                s.1[a] - stats[a].0 + 20.0 * (1.0 - a as f64) - 60.0 * p as f64,
                                0.0,
                            )
                        })
                        .collect(),
                }
            }));
        }
        let chart = Chart {
            title: "Seed 003 Fig. 8: static noise of the TOF board's position".into(),
            x_label: "time (s)".into(),
            y_label: "position - mean, offset (mm)".into(),
            series,
        };
        let per_pose: Vec<String> = self
            .poses
            .iter()
            .map(|pose| format!("{}: {}", pose.name, pose.summary()))
            .collect();
        Report {
            table,
            chart,
            summary: format!(
                "tof-static-noise: {} (seed 003 measured {:.2}, {:.2}, {:.2} mm at its Fig. 8 pose)",
                per_pose.join("; "),
                SEED_STD_MM[0],
                SEED_STD_MM[1],
                SEED_STD_MM[2]
            ),
        }
    }
}

/// `STATIC_NOISE_S` held on the axis (`static`), then as long at Fig. 8's pose (`offset-static`).
pub fn simulate(run: &mut SimulatedRun) -> Result<TofStaticNoise, UnparsedLine> {
    let mut noise = TofStaticNoise::default();
    let mut end_s = STATIC_NOISE_S;
    loop {
        let record = run.next_tof()?;
        if record.t_s > end_s {
            if noise.poses().len() > 1 {
                return Ok(noise);
            }
            run.set_scenario(Scenario::OffsetStatic);
            noise.hold(FIG8_POSE);
            end_s += STATIC_NOISE_S;
            continue;
        }
        noise.push(record.t_s, &record.sample);
    }
}
