//! `cobotsense experiment NAME --out DIR`: the seeds' experiments, run on the simulator through the same
//! parser and pipeline as live data, each writing a CSV, an SVG plot and a one-line summary.

use std::path::{Path, PathBuf};

use crate::config::{SensorArgs, SensorConfig};
use anyhow::{Context, Result};
use clap::{Args, ValueEnum};
use cobotsense_core::chart::Chart;
use cobotsense_core::experiments::{
    DISTANCES_M, Kind, PER_STEP, Report, SAWTOOTH_S, STATIC_NOISE_S, SonarAccuracy, SonarStep, TofSawtooth,
    TofStaticNoise,
};
use cobotsense_core::protocol::{Message, TofSample, TofTruth};
use cobotsense_core::serial::parse_line;
use cobotsense_core::sim::{Scenario, SimConfig, Simulator, Truth};

#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum Experiment {
    /// Seed 000 exp. 1: 10-100 cm in 10 cm steps, 10 measurements each: mean ± error vs true (Fig. 3).
    SonarAccuracy,
    /// Seed 000 exp. 2: step 50 -> 100 cm: distance vs time and the update time (Fig. 4).
    SonarStep,
    /// Seed 003 Fig. 8: static receiver, standard deviation of X, Y, Z over 10 s.
    TofStaticNoise,
    /// Seed 003 Fig. 6: sawtooth (triangle) motion along the axis, measured vs true.
    TofSawtooth,
    /// Seed 004 Table 2: photos (--images) re-exposed from 100 to 1500 lux; top-1 agreement, person
    /// recall and time per level (the models from $COBOTSENSE_MODELS or public/models).
    Lighting,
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
    #[command(flatten)]
    pub sensors: SensorArgs,
}

/// Simulated samples with their truth, through the live pipeline.
struct Run {
    simulator: Simulator,
    pipeline: cobotsense_core::pipeline::Pipeline,
}

impl Run {
    fn next(&mut self) -> Result<(u64, Truth, Message)> {
        let line = self.simulator.next_line();
        let parsed =
            parse_line(line.text.as_bytes()).with_context(|| format!("simulator line {:?}", line.text))?;
        Ok((line.at_ns, line.truth, self.pipeline.sample(&parsed, line.at_ns)))
    }
}

pub fn run(args: &ExperimentArgs) -> Result<()> {
    std::fs::create_dir_all(&args.out).with_context(|| format!("cannot create {}", args.out.display()))?;
    let sensors = SensorConfig::from_args(&args.sensors)?;
    let name = args
        .name
        .to_possible_value()
        .map(|v| v.get_name().to_owned())
        .unwrap_or_default();
    let path = |extension: &str| args.out.join(format!("{name}.{extension}"));
    // Every kind the CLI runs is a sensor experiment with a scenario.
    let simulate = |kind: Kind| {
        let scenario = kind.scenario().unwrap_or(Scenario::Static);
        Run {
            simulator: Simulator::new(
                SimConfig {
                    seed: args.seed,
                    sonar_scenario: scenario,
                    tof_scenario: scenario,
                    ..SimConfig::default()
                },
                sensors.sonar,
                sensors.tof.clone(),
            ),
            pipeline: sensors.pipeline(),
        }
    };
    let report = match args.name {
        Experiment::Lighting => {
            let images = args
                .images
                .as_deref()
                .context("the lighting experiment needs --images DIR")?;
            let (chart, summary) = super::lighting::run(images, &args.out, args.seed)?;
            return finish(&chart, &summary, &path);
        }
        Experiment::SonarAccuracy => sonar_accuracy(&mut simulate(Kind::SonarAccuracy))?,
        Experiment::SonarStep => sonar_step(&mut simulate(Kind::SonarStep))?,
        Experiment::TofStaticNoise => {
            let mut noise = TofStaticNoise::default();
            let mut run = simulate(Kind::TofStaticNoise);
            tof_samples(&mut run, STATIC_NOISE_S, |t_s, _, sample| noise.push(t_s, sample))?;
            noise.report()
        }
        Experiment::TofSawtooth => {
            let mut sawtooth = TofSawtooth::default();
            let mut run = simulate(Kind::TofSawtooth);
            tof_samples(&mut run, SAWTOOTH_S, |t_s, truth, sample| {
                sawtooth.push(t_s, truth.xyz_mm[2], sample)
            })?;
            sawtooth.report()
        }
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

/// Seed 000 exp. 1: the sweep's 10 distances, 10 pings each.
fn sonar_accuracy(run: &mut Run) -> Result<Report> {
    let mut accuracy = SonarAccuracy::default();
    let mut pings = 0;
    while pings < DISTANCES_M.len() * PER_STEP {
        if let (_, Truth::Sonar(truth), Message::Hcsr04(sample)) = run.next()? {
            pings += 1;
            accuracy.push(truth.distance_m, &sample);
        }
    }
    Ok(accuracy.report())
}

/// Seed 000 exp. 2: 10 s of the step scenario (0.5 m, 1.0 m from 5 s).
fn sonar_step(run: &mut Run) -> Result<Report> {
    let mut step = SonarStep::new(1.0);
    loop {
        let (at_ns, truth, message) = run.next()?;
        let t_s = at_ns as f64 * 1e-9;
        if t_s > 10.0 {
            return Ok(step.report());
        }
        if let (Truth::Sonar(truth), Message::Hcsr04(sample)) = (truth, message) {
            step.push(t_s, Some(truth.distance_m), &sample);
        }
    }
}

/// Runs the simulator for `duration_s`, handing each TOF sample with its truth to `take`.
fn tof_samples(
    run: &mut Run,
    duration_s: f64,
    mut take: impl FnMut(f64, &TofTruth, &TofSample),
) -> Result<()> {
    loop {
        let (at_ns, truth, message) = run.next()?;
        let t_s = at_ns as f64 * 1e-9;
        if t_s > duration_s {
            return Ok(());
        }
        if let (Truth::Tof(truth), Message::Tof(sample)) = (truth, message) {
            take(t_s, &truth, &sample);
        }
    }
}
