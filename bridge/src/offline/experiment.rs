//! `cobotsense experiment NAME --out DIR`: the seeds' experiments, run on the simulator through the same
//! parser and pipeline as live data (`lighting` on photos, `tracking-table` on a clip), each writing a
//! CSV, an SVG plot and a one-line summary.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use crate::config::{SensorArgs, SensorConfig};
use anyhow::{Context, Result, bail};
use clap::builder::PossibleValue;
use clap::{Args, ValueEnum};
use cobotsense_core::chart::Chart;
use cobotsense_core::experiments::{
    Kind, Report, SimulatedRun, sonar_accuracy, sonar_step, tof_fov, tof_histogram, tof_linearity, tof_noise,
    tof_sawtooth,
};
use cobotsense_core::sim::Simulator;

#[cfg(feature = "models")]
use super::tracking_table::TrackingTableInput;

/// `NAME`: one of the seeds' experiments that the CLI runs (core's [`Kind`]s but the page's own).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Experiment(pub Kind);

impl ValueEnum for Experiment {
    fn value_variants<'a>() -> &'a [Self] {
        static IN_CLI: OnceLock<Vec<Experiment>> = OnceLock::new();
        IN_CLI.get_or_init(|| Kind::in_cli().map(Experiment).collect())
    }

    fn to_possible_value(&self) -> Option<PossibleValue> {
        Some(PossibleValue::new(self.0.name()).help(help(self.0)))
    }
}

/// The help line of `NAME`'s value: what the run does, and what it needs from the command line.
fn help(kind: Kind) -> &'static str {
    match kind {
        Kind::SonarAccuracy => {
            "Seed 000 exp. 1: 10-100 cm in 10 cm steps, 10 measurements each: mean ± error vs true (Fig. 3)"
        }
        Kind::SonarStep => {
            "Seed 000 exp. 2: step 50 -> 100 cm: distance vs time and the update time (Fig. 4)"
        }
        Kind::TofStaticNoise => {
            "Seed 003 Fig. 8: static receiver, standard deviation of X, Y, Z over 10 s on the axis and 10 s at \
             the seed's Fig. 8 pose (140, 80, 410) mm"
        }
        Kind::TofSawtooth => "Seed 003 Fig. 6: sawtooth (triangle) motion along the axis, measured vs true",
        Kind::TofLinearity => {
            "Seed 003 Fig. 4: one pair's measured vs true distance over 2-750 mm along the axis"
        }
        Kind::TofFov => "Seed 003 Fig. 5: the widest receiving angle at 20-700 mm, receiver moved sideways",
        Kind::TofHistogram => "Seed 003 Fig. 3a: histogram and σ of 4200 records of one pair's distance",
        Kind::Lighting => {
            "Seed 004 Table 2: photos (--images) re-exposed from 100 to 1500 lux; top-1 agreement, person \
             recall and time per level (the models from $COBOTSENSE_MODELS or public/models)"
        }
        Kind::TrackingTable => {
            "Seed 002 Table 1: CAMShift person tracking on a clip (--y4m), one run per person the detector \
             finds at the start: ms per frame, FPS, window size and accuracy (% of frames on a reference \
             person)"
        }
        // Not offered (the page's own); its title, should it ever be.
        Kind::CloudRates => Kind::CloudRates.title(),
    }
}

#[derive(Debug, Args)]
pub struct ExperimentArgs {
    pub name: Experiment,
    /// Folder for NAME.csv, NAME.svg and NAME.summary.txt.
    #[arg(long)]
    pub out: PathBuf,
    /// Simulator seed (and the sensor noise of `lighting`).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Folder of PNG/JPEG photos (`lighting` only).
    #[arg(long, value_name = "DIR")]
    pub images: Option<PathBuf>,
    /// Models folder (`lighting`, `tracking-table`) [default: $COBOTSENSE_MODELS, public/models,
    /// dist/models, <folder of the binary>/models].
    #[arg(long, value_name = "DIR")]
    pub models: Option<PathBuf>,
    /// YUV4MPEG2 clip, 8-bit 4:2:0 (`tracking-table` only).
    #[arg(long, value_name = "FILE")]
    pub y4m: Option<PathBuf>,
    /// Reference boxes for the accuracy (`tracking-table`): a CSV whose header names the columns
    /// `frame,box_x,box_y,box_w,box_h` (frames from 0; other columns ignored, so a `cobotsense track` CSV
    /// serves) [default: the person detector's people in each frame].
    #[arg(long, value_name = "CSV")]
    pub reference: Option<PathBuf>,
    /// At most this many runs (`tracking-table`): one per person found at the start, most confident first.
    #[arg(long, default_value_t = 5)]
    pub runs: usize,
    #[command(flatten)]
    pub sensors: SensorArgs,
}

pub fn run(args: &ExperimentArgs) -> Result<()> {
    std::fs::create_dir_all(&args.out).with_context(|| format!("cannot create {}", args.out.display()))?;
    let sensors = SensorConfig::from_args(&args.sensors)?;
    let Experiment(kind) = args.name;
    let name = kind.name();
    let path = |extension: &str| args.out.join(format!("{name}.{extension}"));
    let simulate = |kind: Kind| {
        let simulator = Simulator::new(kind.sim_config(args.seed), sensors.sonar, sensors.tof.clone());
        SimulatedRun::new(simulator, sensors.pipeline(), sensors.tof.clone())
    };
    if let Some(models) = args.models.as_deref().filter(|m| !m.is_dir()) {
        bail!("--models {}: not a folder", models.display());
    }
    let report = match kind {
        #[cfg(feature = "models")]
        Kind::TrackingTable => super::tracking_table::run(&TrackingTableInput {
            y4m: args
                .y4m
                .as_deref()
                .context("the tracking-table experiment needs --y4m FILE")?,
            reference: args.reference.as_deref(),
            models: args.models.as_deref(),
            runs: args.runs,
        })?,
        #[cfg(feature = "models")]
        Kind::Lighting => {
            let images = args
                .images
                .as_deref()
                .context("the lighting experiment needs --images DIR")?;
            let (chart, summary) =
                super::lighting::run(images, args.models.as_deref(), &args.out, args.seed)?;
            return finish(&chart, &summary, &path);
        }
        #[cfg(not(feature = "models"))]
        Kind::TrackingTable | Kind::Lighting => {
            return crate::build_features::require(
                crate::build_features::Feature::Models,
                &format!("cobotsense experiment {name}"),
            );
        }
        Kind::SonarAccuracy => sonar_accuracy::simulate(&mut simulate(kind))?.report(),
        Kind::SonarStep => sonar_step::simulate(&mut simulate(kind))?,
        Kind::TofStaticNoise => tof_noise::simulate(&mut simulate(kind))?.report(),
        Kind::TofSawtooth => tof_sawtooth::simulate(&mut simulate(kind))?,
        Kind::TofLinearity => tof_linearity::simulate(&mut simulate(kind))?,
        Kind::TofFov => tof_fov::simulate(&mut simulate(kind))?.report(),
        Kind::TofHistogram => tof_histogram::simulate(&mut simulate(kind))?,
        Kind::CloudRates => bail!("{name} runs in the page only (it needs the 3D view)"),
    };
    write_report(&report, &path)
}

/// Writes the table, the plot and the summary and says where they are.
fn write_report(report: &Report, path: &dyn Fn(&str) -> PathBuf) -> Result<()> {
    write(&path("csv"), &report.table.to_csv())?;
    finish(&report.chart, &report.summary, path)
}

/// Writes the plot and the summary next to the CSV and says where they are.
fn finish(chart: &Chart, summary: &str, path: &dyn Fn(&str) -> PathBuf) -> Result<()> {
    write(&path("svg"), &chart.to_svg())?;
    write(&path("summary.txt"), &format!("{summary}\n"))?;
    println!("{summary}");
    println!(
        "wrote {}, {} and {}",
        path("csv").display(),
        path("svg").display(),
        path("summary.txt").display()
    );
    Ok(())
}

fn write(path: &Path, text: &str) -> Result<()> {
    std::fs::write(path, text).with_context(|| format!("cannot write {}", path.display()))
}
