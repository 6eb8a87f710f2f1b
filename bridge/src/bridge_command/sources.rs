//! The sample sources of the `bridge` command, one of three: serial port readers, the simulator, or
//! a recording played back; each feeds its lines through the one pipeline (`ingest`) into the fan-out.

use std::sync::Arc;
use std::time::Duration;

use anyhow::{Result, bail};
use cobotsense_core::protocol::{Source, Stream};
use cobotsense_core::sim::{Scenario, SimConfig, Simulator};
use tokio::sync::mpsc;

use super::args::BridgeArgs;
use crate::config::SensorConfig;
use crate::fanout::Fanout;
use crate::ingest::Ingest;
use crate::record::Replay;
use crate::serial::{PortReader, ReaderSettings};

/// The running sample sources and what the pages are told about them.
pub struct Sources {
    pub fanout: Arc<Fanout>,
    pub streams: Vec<Stream>,
    pub simulator_control: Option<mpsc::Sender<Scenario>>,
    pub greeting: String,
    pub replay: Option<Arc<Replay>>,
}

/// Starts the serial port readers, or the simulator when no port is given (inside the runtime).
pub fn start_sources(args: &BridgeArgs, sensors: &SensorConfig) -> Result<Sources> {
    let ports: Vec<(Stream, &String)> = [
        (Stream::Hcsr04, args.hcsr04.as_ref()),
        (Stream::Tof, args.tof.as_ref()),
    ]
    .into_iter()
    .filter_map(|(stream, port)| port.map(|port| (stream, port)))
    .collect();
    let recorder = crate::record::Recorder::create(
        args.record.as_deref(),
        args.record_profile,
        &sensors.sonar,
        args.raw_log.as_deref(),
    )?;
    if let Some(path) = &args.replay {
        return start_replay(args, sensors, path, recorder);
    }
    if ports.is_empty() {
        return Ok(start_simulator(args, sensors, recorder));
    }
    if !(args.silent_after_s.is_finite() && args.silent_after_s > 0.0) {
        bail!("--silent-after-s must be a positive number of seconds");
    }
    let fanout = Arc::new(Fanout::new(Source::Serial, recorder));
    let settings = ReaderSettings {
        baud: args.baud,
        silent_after: Duration::from_secs_f64(args.silent_after_s),
    };
    let mut described = Vec::new();
    for (stream, port) in &ports {
        let reader = PortReader {
            path: (*port).clone(),
            stream: *stream,
            settings: settings.clone(),
            fanout: fanout.clone(),
            ingest: Ingest::new((*port).clone(), sensors.pipeline(), fanout.clone()),
        };
        reader.spawn();
        described.push(format!("{} on {port}", stream_name(*stream)));
    }
    Ok(Sources {
        fanout,
        streams: ports.iter().map(|(stream, _)| *stream).collect(),
        simulator_control: None,
        greeting: format!("serial: {} at {} baud", described.join(", "), args.baud),
        replay: None,
    })
}

fn stream_name(stream: Stream) -> &'static str {
    match stream {
        Stream::Hcsr04 => "HC-SR04 pair",
        Stream::Tof => "TOF board",
    }
}

fn start_replay(
    args: &BridgeArgs,
    sensors: &SensorConfig,
    path: &std::path::Path,
    recorder: Option<crate::record::Recorder>,
) -> Result<Sources> {
    if !(args.speed.is_finite() && args.speed > 0.0) {
        bail!("--speed must be a positive number (1 = as recorded)");
    }
    let lines = crate::record::read_raw_lines(path)?;
    let topics: std::collections::BTreeSet<&str> = lines.iter().map(|line| line.topic.as_str()).collect();
    let greeting = format!(
        "replaying {} ({} lines from {}) at {}x, from the first sample for each client",
        path.display(),
        lines.len(),
        topics.into_iter().collect::<Vec<_>>().join(", "),
        args.speed
    );
    let replay = Arc::new(Replay {
        lines: Arc::new(lines),
        pipeline: sensors.pipeline(),
        speed: args.speed,
    });
    // The shared fan-out feeds the sinks that are not clients (the recording, Zenoh): one playback, now.
    let fanout = Arc::new(Fanout::new(Source::Replay, recorder));
    if args.record.is_some() || args.raw_log.is_some() || args.zenoh {
        let (replay, fanout) = (replay.clone(), fanout.clone());
        tokio::spawn(async move { replay.play(fanout).await });
    }
    Ok(Sources {
        fanout,
        streams: vec![Stream::Hcsr04, Stream::Tof],
        simulator_control: None,
        greeting,
        replay: Some(replay),
    })
}

fn start_simulator(
    args: &BridgeArgs,
    sensors: &SensorConfig,
    recorder: Option<crate::record::Recorder>,
) -> Sources {
    let sim_config = SimConfig {
        seed: args.seed,
        dwell: args.dwell,
        speed_mm_s: args.speed_mm_s,
        thermometer_bias_c: args.thermometer_bias_c,
        thermometer_lag_s: args.thermometer_lag_s,
        sonar_stagger_ms: args.sonar_stagger_ms,
        step_ramp_s: args.step_ramp_s,
        sonar_scenario: args.scenario.unwrap_or(Scenario::Static),
        tof_scenario: args.scenario.unwrap_or(Scenario::Triangle),
        ..SimConfig::default()
    };
    let fanout = Arc::new(Fanout::new(Source::Simulator, recorder));
    let (control_sender, control) = mpsc::channel(8);
    let mode = sensors.sonar.mode.name();
    let greeting = format!(
        "simulated sensors: HC-SR04 pair {} ({mode}, {} target), TOF board {} (seed {})",
        sim_config.sonar_scenario.name(),
        sensors.sonar.target.name(),
        sim_config.tof_scenario.name(),
        sim_config.seed
    );
    let simulator = Simulator::new(sim_config, sensors.sonar, sensors.tof.clone());
    let ingest = Ingest::new("simulator".into(), sensors.pipeline(), fanout.clone());
    tokio::spawn(crate::simulate::run(fanout.clone(), simulator, ingest, control));
    Sources {
        fanout,
        streams: vec![Stream::Hcsr04, Stream::Tof],
        simulator_control: Some(control_sender),
        greeting,
        replay: None,
    }
}
