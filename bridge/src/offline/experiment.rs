//! `cobotsense experiment NAME --out DIR`: the seeds' experiments, run on the simulator through the same
//! parser and pipeline as live data, each writing a CSV, an SVG plot and a one-line summary.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use clap::{Args, ValueEnum};
use cobotsense_core::chart::{Chart, Series, Style};
use cobotsense_core::protocol::Message;
use cobotsense_core::serial::parse_line;
use cobotsense_core::sim::{Scenario, SimConfig, Simulator, Truth};
use cobotsense_core::ultrasonic::sonar::seed_000;

use super::csv::{CsvWriter, opt};
use crate::cli::SensorArgs;
use crate::config::SensorConfig;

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
    if let Experiment::Lighting = args.name {
        let images = args
            .images
            .as_deref()
            .context("the lighting experiment needs --images DIR")?;
        let (chart, summary) = super::lighting::run(images, &args.out, args.seed)?;
        return finish(&chart, &summary, &path);
    }
    let scenario = match args.name {
        Experiment::SonarAccuracy => Scenario::Sweep,
        Experiment::SonarStep => Scenario::Step,
        Experiment::TofStaticNoise => Scenario::Static,
        Experiment::TofSawtooth | Experiment::Lighting => Scenario::Triangle,
    };
    let config = SimConfig {
        seed: args.seed,
        sonar_scenario: scenario,
        tof_scenario: scenario,
        ..SimConfig::default()
    };
    let mut run = Run {
        simulator: Simulator::new(config, sensors.sonar, sensors.tof.clone()),
        pipeline: sensors.pipeline(),
    };
    let (chart, summary) = match args.name {
        Experiment::SonarAccuracy => sonar_accuracy(&mut run, &path("csv"))?,
        Experiment::SonarStep => sonar_step(&mut run, &path("csv"))?,
        Experiment::TofStaticNoise => tof_static_noise(&mut run, &path("csv"))?,
        Experiment::TofSawtooth => tof_sawtooth(&mut run, &path("csv"))?,
        Experiment::Lighting => unreachable!("run above"),
    };
    finish(&chart, &summary, &path)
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

fn mean_std(values: &[f64]) -> (f64, f64) {
    let n = values.len().max(1) as f64;
    let mean = values.iter().sum::<f64>() / n;
    let var = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0).max(1.0);
    (mean, var.sqrt())
}

/// Seed 000 exp. 1's table and plot series, built step by step.
struct Accuracy {
    out: CsvWriter,
    measured: Vec<(f64, f64, f64)>,
    seed_eq3: Vec<(f64, f64, f64)>,
    ideal: Vec<(f64, f64, f64)>,
    unseen: Vec<String>,
    worst_error_m: f64,
}

impl Accuracy {
    /// Closes the step at `true_m` with its valid samples (D, ΔD, seed eq. 3 D).
    fn step(&mut self, true_m: f64, samples: &[(f64, f64, f64)]) -> Result<()> {
        let n = samples.len().max(1) as f64;
        let (mean, std) = mean_std(&samples.iter().map(|s| s.0).collect::<Vec<_>>());
        let error = samples.iter().map(|s| s.1).sum::<f64>() / n;
        let eq3 = samples.iter().map(|s| s.2).sum::<f64>() / n;
        let has = !samples.is_empty();
        self.out.row(&[
            true_m.to_string(),
            samples.len().to_string(),
            opt(has.then_some(mean)),
            opt((samples.len() > 1).then_some(std)),
            opt(has.then_some(error)),
            opt(has.then_some(eq3)),
        ])?;
        if has {
            self.measured.push((true_m, mean, error));
            self.seed_eq3.push((true_m, eq3, 0.0));
            self.worst_error_m = self.worst_error_m.max((mean - true_m).abs());
        } else {
            self.unseen.push(format!("{true_m:.1}"));
        }
        self.ideal.push((true_m, true_m, 0.0));
        Ok(())
    }
}

fn sonar_accuracy(run: &mut Run, csv: &Path) -> Result<(Chart, String)> {
    let mut table = Accuracy {
        out: CsvWriter::create(csv, "true_m,n,mean_m,std_m,dD_m,seed_eq3_mean_m")?,
        measured: Vec::new(),
        seed_eq3: Vec::new(),
        ideal: Vec::new(),
        unseen: Vec::new(),
        worst_error_m: 0.0,
    };
    let theta = 15f64.to_radians();
    let mut step = Vec::new();
    let mut current_true: Option<f64> = None;
    // 10 steps x 10 pings; interleaved TOF lines are skipped.
    let mut pings = 0;
    while pings < 100 {
        let (_, truth, message) = run.next()?;
        let (Truth::Sonar(truth), Message::Hcsr04(sample)) = (truth, message) else {
            continue;
        };
        pings += 1;
        if let Some(previous) = current_true.filter(|t| (t - truth.distance_m).abs() > 1e-9) {
            table.step(previous, &step)?;
            step.clear();
        }
        current_true = Some(truth.distance_m);
        if let (true, Some(d), Some(e), Some(d1), Some(d2)) = (
            sample.valid,
            sample.distance_m,
            sample.distance_err_m,
            sample.d1_m,
            sample.d2_m,
        ) {
            step.push((d, e, seed_000::distance_eq3_m(d1, d2, theta)));
        }
    }
    if let Some(last) = current_true {
        table.step(last, &step)?;
    }
    let Accuracy {
        out,
        measured,
        seed_eq3,
        ideal,
        unseen,
        worst_error_m,
    } = table;
    out.finish()?;
    let unseen = if unseen.is_empty() {
        String::new()
    } else {
        format!(
            "; no valid pair at {} m (the point-like object is outside the beams there)",
            unseen.join(", ")
        )
    };
    let chart = Chart {
        title: "Seed 000 exp. 1: HC-SR04 pair, 10 measurements per distance (simulated)".into(),
        x_label: "true distance D (m)".into(),
        y_label: "measured D (m)".into(),
        series: vec![
            Series {
                name: "mean ± ΔD (this project)".into(),
                style: Style::ErrorBars,
                points: measured,
            },
            Series {
                name: "ideal".into(),
                style: Style::Line,
                points: ideal,
            },
            Series {
                name: "seed eq. 3 (wrong physics)".into(),
                style: Style::Points,
                points: seed_eq3,
            },
        ],
    };
    let summary = format!(
        "sonar-accuracy: worst |mean - true| = {:.1} mm over the seen distances{unseen}",
        worst_error_m * 1000.0
    );
    Ok((chart, summary))
}

fn sonar_step(run: &mut Run, csv: &Path) -> Result<(Chart, String)> {
    let mut out = CsvWriter::create(csv, "t_s,D_m,dD_m,valid,true_D_m")?;
    let (mut measured, mut truth_line) = (Vec::new(), Vec::new());
    let mut valid_times = Vec::new();
    let mut settled_at = None;
    loop {
        let (at_ns, truth, message) = run.next()?;
        let t_s = at_ns as f64 * 1e-9;
        if t_s > 10.0 {
            break;
        }
        let (Truth::Sonar(truth), Message::Hcsr04(sample)) = (truth, message) else {
            continue;
        };
        out.row(&[
            t_s.to_string(),
            opt(sample.distance_m),
            opt(sample.distance_err_m),
            sample.valid.to_string(),
            truth.distance_m.to_string(),
        ])?;
        truth_line.push((t_s, truth.distance_m, 0.0));
        if let (true, Some(d)) = (sample.valid, sample.distance_m) {
            measured.push((t_s, d, 0.0));
            valid_times.push(t_s);
            let error = sample.distance_err_m.unwrap_or(0.0);
            if settled_at.is_none() && t_s >= 5.0 && (d - 1.0).abs() <= 2.0 * error {
                settled_at = Some(t_s - 5.0);
            }
        }
    }
    out.finish()?;
    let intervals: Vec<f64> = valid_times.windows(2).map(|w| w[1] - w[0]).collect();
    let (update_s, _) = mean_std(&intervals);
    let chart = Chart {
        title: "Seed 000 exp. 2: step 50 -> 100 cm (simulated)".into(),
        x_label: "time (s)".into(),
        y_label: "D (m)".into(),
        series: vec![
            Series {
                name: "measured D".into(),
                style: Style::Points,
                points: measured,
            },
            Series {
                name: "true D".into(),
                style: Style::Line,
                points: truth_line,
            },
        ],
    };
    let settled = settled_at.map_or("never".to_owned(), |s| format!("{:.0} ms", s * 1000.0));
    Ok((
        chart,
        format!(
            "sonar-step: mean update time {:.1} ms, within 2ΔD of 1.0 m after the step: {settled}",
            update_s * 1000.0
        ),
    ))
}

/// One valid TOF sample: time, measured and true position (mm).
struct TofPoint(f64, [f64; 3], [f64; 3]);

fn tof_samples(run: &mut Run, duration_s: f64) -> Result<Vec<TofPoint>> {
    let mut samples = Vec::new();
    loop {
        let (at_ns, truth, message) = run.next()?;
        let t_s = at_ns as f64 * 1e-9;
        if t_s > duration_s {
            return Ok(samples);
        }
        if let (Truth::Tof(truth), Message::Tof(sample)) = (truth, message)
            && let (true, Some(xyz)) = (sample.valid, sample.xyz_mm)
        {
            samples.push(TofPoint(t_s, xyz, truth.xyz_mm));
        }
    }
}

fn tof_static_noise(run: &mut Run, csv: &Path) -> Result<(Chart, String)> {
    let samples = tof_samples(run, 10.0)?;
    let mut out = CsvWriter::create(csv, "t_s,x_mm,y_mm,z_mm")?;
    for TofPoint(t_s, xyz, _) in &samples {
        out.row(&[
            t_s.to_string(),
            xyz[0].to_string(),
            xyz[1].to_string(),
            xyz[2].to_string(),
        ])?;
    }
    out.finish()?;
    let stats: Vec<(f64, f64)> = (0..3)
        .map(|a| mean_std(&samples.iter().map(|s| s.1[a]).collect::<Vec<_>>()))
        .collect();
    let series = ["X", "Y", "Z"]
        .iter()
        .enumerate()
        .map(|(a, name)| Series {
            name: format!("{name} - mean, std {:.2} mm", stats[a].1),
            style: Style::Line,
            // Shifted apart for clarity, as in the seed's figure.
            points: samples
                .iter()
                .map(|s| (s.0, s.1[a] - stats[a].0 + 20.0 * (1.0 - a as f64), 0.0))
                .collect(),
        })
        .collect();
    let chart = Chart {
        title: "Seed 003 Fig. 8: static noise, receiver 400 mm ahead (simulated, σ = 0.53 mm per distance)"
            .into(),
        x_label: "time (s)".into(),
        y_label: "position - mean, offset (mm)".into(),
        series,
    };
    Ok((
        chart,
        format!(
            "tof-static-noise: std X {:.2} mm, Y {:.2} mm, Z {:.2} mm over {} samples (seed 003 measured 1.10, 0.96, 0.83 mm)",
            stats[0].1,
            stats[1].1,
            stats[2].1,
            samples.len()
        ),
    ))
}

fn tof_sawtooth(run: &mut Run, csv: &Path) -> Result<(Chart, String)> {
    let samples = tof_samples(run, 12.0)?;
    let mut out = CsvWriter::create(csv, "t_s,z_mm,true_z_mm")?;
    for TofPoint(t_s, xyz, truth) in &samples {
        out.row(&[t_s.to_string(), xyz[2].to_string(), truth[2].to_string()])?;
    }
    out.finish()?;
    let errors: Vec<f64> = samples.iter().map(|s| s.1[2] - s.2[2]).collect();
    let (bias, std) = mean_std(&errors);
    let chart = Chart {
        title: "Seed 003 Fig. 6: triangle motion along the axis, 150 mm/s (simulated)".into(),
        x_label: "time (s)".into(),
        y_label: "z (mm)".into(),
        series: vec![
            Series {
                name: "measured z".into(),
                style: Style::Line,
                points: samples.iter().map(|s| (s.0, s.1[2], 0.0)).collect(),
            },
            Series {
                name: "true z".into(),
                style: Style::Line,
                points: samples.iter().map(|s| (s.0, s.2[2], 0.0)).collect(),
            },
        ],
    };
    Ok((
        chart,
        format!(
            "tof-sawtooth: z error {bias:.2} ± {std:.2} mm over {} samples",
            samples.len()
        ),
    ))
}
