//! The page's experiments (seeds 000, 002, 003 and 004) as one-click runs: which experiment, whether it
//! runs unattended on the simulator or guided on real hardware, feeding each sample (or, for seed 004's
//! Table 1, each frame the 3D view draws; for seed 002's Table 1, each camera frame the tracker steps)
//! to `core`'s accumulators, and the report at the end. Plain state, tested natively; the panels draw
//! it.

pub use cobotsense_core::experiments::Kind;
use cobotsense_core::experiments::{
    CloudRateRun, DISTANCES_M, PER_STEP, Report, SAWTOOTH_S, STATIC_NOISE_S, SonarAccuracy, SonarStep,
    TofFov, TofHistogram, TofLinearity, TofSawtooth, TofStaticNoise, TrackedFrame, TrackingRuns, Venue,
    tof_histogram,
};
use cobotsense_core::protocol::{Hcsr04Sample, TofSample};
use cobotsense_core::sim::tof_sweeps::{
    AXIAL_SWEEP_SAMPLES, FOV_DISTANCES_MM, LATERAL_SWEEP_SAMPLES, LINEARITY_DISTANCES_MM,
};
use cobotsense_core::sim::{SONAR_STEP_FROM_M, SONAR_STEP_TO_M, TOF_STATIC_Z_MM};
use cobotsense_core::ultrasonic::tof::{Layout, TofGeometry};

/// The step experiment records this long after the step.
const AFTER_STEP_S: f64 = 5.0;
/// ... and gives up on a step this long after it started.
const STEP_TIMEOUT_S: f64 = 30.0;

#[derive(Debug, Clone)]
enum Accumulator {
    Accuracy(SonarAccuracy),
    Step(SonarStep),
    Noise(TofStaticNoise),
    Sawtooth(TofSawtooth),
    Linearity(TofLinearity),
    Fov(TofFov),
    Histogram(TofHistogram),
    Rates(CloudRateRun),
    Tracking(TrackingRuns),
    /// An experiment the page does not run (`Kind::venue`): it never starts.
    Elsewhere,
}

/// Where a run is.
#[derive(Debug, Clone, PartialEq)]
pub enum Phase {
    Idle,
    /// Unattended: waiting for the simulator's scenario to start (its first level in the truth).
    WaitingForScenario,
    /// Guided accuracy run: waiting for the user to place the object at the next distance.
    WaitingForUser {
        true_m: f64,
    },
    Running,
    Done,
    Failed(String),
}

impl Phase {
    /// One word for the page's `data-phase` and the test hook.
    pub fn name(&self) -> &'static str {
        match self {
            Phase::Idle => "idle",
            Phase::WaitingForScenario => "waiting",
            Phase::WaitingForUser { .. } => "guided",
            Phase::Running => "running",
            Phase::Done => "done",
            Phase::Failed(_) => "failed",
        }
    }
}

/// A guided accuracy run's current distance: where the user put the object, and how many of the next
/// pings are still to be taken there.
#[derive(Debug, Clone, Copy, PartialEq)]
struct GuidedDistance {
    true_m: f64,
    pings_left: usize,
}

#[derive(Debug, Clone)]
pub struct Lab {
    pub kind: Kind,
    /// Unattended on the simulator (truth in the samples) or guided on hardware.
    pub simulated: bool,
    pub phase: Phase,
    accumulator: Accumulator,
    first_t_ns: Option<u64>,
    /// Seconds from the run's first sample to its latest.
    elapsed_s: f64,
    /// Guided accuracy: the distance being measured and the pings still wanted there.
    guided: Option<GuidedDistance>,
    /// The last truth seen while waiting for the sweep to (re)start.
    previous_truth_m: Option<f64>,
    pub report: Option<Report>,
    pub samples: usize,
    /// The 3D view's clock at its last poll (the Table 1 run's progress).
    view_now_ms: f64,
    /// The TOF board's layout the single-pair runs convert times with: the default geometry, as the
    /// 3D view draws it (`None` if it does not solve).
    layout: Option<Layout>,
    /// TOF samples a single-pair run has taken (its schedule's length ends it).
    tof_samples: u64,
}

impl Default for Lab {
    fn default() -> Self {
        Self::new(Kind::SonarAccuracy, true)
    }
}

fn seconds_since(first_t_ns: u64, t_ns: u64) -> f64 {
    t_ns.saturating_sub(first_t_ns) as f64 * 1e-9
}

impl Lab {
    pub fn new(kind: Kind, simulated: bool) -> Self {
        Self {
            kind,
            simulated,
            phase: Phase::Idle,
            accumulator: Self::accumulator(kind, SONAR_STEP_TO_M),
            first_t_ns: None,
            elapsed_s: 0.0,
            guided: None,
            previous_truth_m: None,
            report: None,
            samples: 0,
            view_now_ms: 0.0,
            layout: TofGeometry::default().layout().ok(),
            tof_samples: 0,
        }
    }

    /// A fresh accumulator; `step_to_m` is where the step experiment's object ends up.
    fn accumulator(kind: Kind, step_to_m: f64) -> Accumulator {
        match kind {
            Kind::SonarAccuracy => Accumulator::Accuracy(SonarAccuracy::default()),
            Kind::SonarStep => Accumulator::Step(SonarStep::new(step_to_m)),
            Kind::TofStaticNoise => Accumulator::Noise(TofStaticNoise::default()),
            Kind::TofSawtooth => Accumulator::Sawtooth(TofSawtooth::default()),
            Kind::TofLinearity => Accumulator::Linearity(TofLinearity::default()),
            Kind::TofFov => Accumulator::Fov(TofFov::default()),
            Kind::TofHistogram => Accumulator::Histogram(TofHistogram::default()),
            Kind::CloudRates => Accumulator::Rates(CloudRateRun::default()),
            Kind::TrackingTable => Accumulator::Tracking(TrackingRuns::default()),
            Kind::Lighting => Accumulator::Elsewhere,
        }
    }

    pub fn is_active(&self) -> bool {
        matches!(
            self.phase,
            Phase::WaitingForScenario | Phase::WaitingForUser { .. } | Phase::Running
        )
    }

    /// Starts a fresh run of `kind`; on the simulator the caller switches it to `kind.scenario()`.
    /// `step_to_m` is the distance after the step for a guided step run.
    pub fn start(kind: Kind, simulated: bool, step_to_m: f64) -> Lab {
        let mut lab = Lab::new(kind, simulated);
        if !simulated {
            lab.accumulator = Self::accumulator(kind, step_to_m);
        }
        lab.phase = match (kind.hardware_instructions(), simulated) {
            _ if kind.venue() == Venue::Cli => Phase::Failed(format!(
                "{} runs in the CLI only: cobotsense experiment {}",
                kind.name(),
                kind.name()
            )),
            // The Table 1 runs need frames, not the simulator: they run from the next frame.
            _ if kind.scenario().is_none() => Phase::Running,
            (_, true) => Phase::WaitingForScenario,
            (None, false) => Phase::Failed(format!(
                "{} needs the simulator's ground truth: start the bridge with --simulate",
                kind.name()
            )),
            (Some(_), false) if kind == Kind::SonarAccuracy => Phase::WaitingForUser {
                true_m: DISTANCES_M[0],
            },
            (Some(_), false) => Phase::Running,
        };
        lab
    }

    /// Guided accuracy: the object is at `true_m` now; take the next `PER_STEP` samples there.
    pub fn take(&mut self, true_m: f64) {
        if let Phase::WaitingForUser { .. } = self.phase {
            self.guided = Some(GuidedDistance {
                true_m,
                pings_left: PER_STEP,
            });
            self.phase = Phase::Running;
        }
    }

    /// Guided step: the user moved the object now (`t_ns` on the bridge's clock: the last sample's).
    pub fn mark_step(&mut self, t_ns: u64) {
        if let (Accumulator::Step(step), Some(first)) = (&mut self.accumulator, self.first_t_ns) {
            step.mark_step(seconds_since(first, t_ns));
        }
    }

    /// Ends a guided accuracy run early (the distances measured so far make the report).
    pub fn finish(&mut self) {
        if self.is_active() {
            self.complete();
        }
    }

    /// 0..1 for the progress bar.
    pub fn progress(&self) -> f64 {
        let elapsed = |total: f64| match (self.first_t_ns, &self.phase) {
            (_, Phase::Done) => 1.0,
            (Some(_), _) => (self.elapsed_s / total).clamp(0.0, 1.0),
            _ => 0.0,
        };
        match &self.accumulator {
            Accumulator::Accuracy(acc) => {
                if self.phase == Phase::Done {
                    return 1.0;
                }
                let done = acc.steps().iter().map(|s| s.pings.min(PER_STEP)).sum::<usize>();
                done as f64 / (DISTANCES_M.len() * PER_STEP) as f64
            }
            Accumulator::Step(step) => match step.step_at_s() {
                Some(at) => elapsed(at + AFTER_STEP_S),
                None => elapsed(STEP_TIMEOUT_S) * 0.5,
            },
            Accumulator::Noise(_) => elapsed(STATIC_NOISE_S),
            Accumulator::Sawtooth(_) => elapsed(SAWTOOTH_S),
            Accumulator::Linearity(_) => self.tof_samples as f64 / AXIAL_SWEEP_SAMPLES as f64,
            Accumulator::Fov(_) => self.tof_samples as f64 / LATERAL_SWEEP_SAMPLES as f64,
            Accumulator::Histogram(histogram) => histogram.len() as f64 / tof_histogram::RECORDS as f64,
            Accumulator::Rates(run) => run.progress(self.view_now_ms),
            Accumulator::Tracking(runs) => runs.progress(),
            Accumulator::Elsewhere => 0.0,
        }
    }

    /// The 3D view is being driven by a Table 1 run (it builds its own clouds from the newest frame).
    pub fn drives_cloud(&self) -> bool {
        self.phase == Phase::Running && matches!(self.accumulator, Accumulator::Rates(_))
    }

    /// Table 1: the 3D view polls at `now_ms`; the arrival time of the frame it should build and draw now,
    /// if one is due. Ends the run after its last rate.
    pub fn take_cloud_frame(&mut self, now_ms: f64) -> Option<f64> {
        let Accumulator::Rates(run) = &mut self.accumulator else {
            return None;
        };
        if self.phase != Phase::Running {
            return None;
        }
        self.view_now_ms = now_ms;
        let frame = run.take_frame(now_ms);
        if run.is_done() {
            self.complete();
        }
        frame
    }

    /// Table 1: the frame that arrived at `arrival_ms` was drawn at `drawn_ms`.
    pub fn cloud_drawn(
        &mut self,
        arrival_ms: f64,
        drawn_ms: f64,
        build_ms: f64,
        render_ms: f64,
        points: usize,
    ) {
        if let Accumulator::Rates(run) = &mut self.accumulator {
            run.drawn(arrival_ms, drawn_ms, build_ms, render_ms, points);
            self.samples += 1;
        }
    }

    /// Seed 004 Table 1: the classifier (in the worker) finished a run of `ms`.
    pub fn classified(&mut self, ms: f64) {
        if let (Accumulator::Rates(run), Phase::Running) = (&mut self.accumulator, &self.phase) {
            run.classified(ms);
        }
    }

    /// Seed 002 Table 1 is running: it wants each camera frame's track.
    pub fn takes_track_frames(&self) -> bool {
        self.phase == Phase::Running && matches!(self.accumulator, Accumulator::Tracking(_))
    }

    /// Seed 002 Table 1: the camera loop processed a frame at `now_ms` (page clock) with this track
    /// (`None`: no track in that frame). Ends the run after its last part.
    pub fn on_track_frame(&mut self, now_ms: f64, frame: Option<TrackedFrame>) {
        let Accumulator::Tracking(runs) = &mut self.accumulator else {
            return;
        };
        if self.phase != Phase::Running {
            return;
        }
        self.samples += usize::from(frame.is_some());
        if runs.push(now_ms, frame) {
            if runs.table().runs() == 0 {
                self.phase = Phase::Failed(
                    "no person was tracked: start the webcam or the demo video with someone in view".into(),
                );
            } else {
                self.complete();
            }
        }
    }

    /// Ends a running experiment with a reason the panel shows.
    pub fn fail(&mut self, why: String) {
        if self.is_active() {
            self.phase = Phase::Failed(why);
        }
    }

    pub fn on_sonar(&mut self, sample: &Hcsr04Sample) {
        let truth = sample.truth.map(|t| t.distance_m);
        let started = self.phase == Phase::WaitingForScenario
            && match self.kind {
                // The sweep (re)starts at its first level: a change into it from another level.
                Kind::SonarAccuracy => truth.is_some_and(|t| {
                    let at_start = (t - DISTANCES_M[0]).abs() < 1e-9;
                    let from_elsewhere = self.previous_truth_m.is_some_and(|p| (p - t).abs() > 1e-9);
                    at_start && from_elsewhere
                }),
                Kind::SonarStep => truth.is_some_and(|t| (t - SONAR_STEP_FROM_M).abs() < 1e-9),
                _ => false,
            };
        self.previous_truth_m = truth;
        let Some(t_s) = self.running_at(started, sample.t_ns) else {
            return;
        };
        match &mut self.accumulator {
            Accumulator::Accuracy(acc) => {
                let true_m = match (self.simulated, &mut self.guided) {
                    (true, _) => truth,
                    (false, Some(guided)) => {
                        guided.pings_left -= 1;
                        Some(guided.true_m)
                    }
                    (false, None) => None,
                };
                let Some(true_m) = true_m else { return };
                acc.push(true_m, sample);
                self.samples += 1;
                let pings: usize = acc.steps().iter().map(|s| s.pings).sum();
                if self.simulated && pings >= DISTANCES_M.len() * PER_STEP {
                    self.complete();
                } else if let Some(done) = self.guided.filter(|g| g.pings_left == 0) {
                    self.guided = None;
                    match DISTANCES_M.iter().find(|d| **d > done.true_m + 1e-9) {
                        Some(next) => self.phase = Phase::WaitingForUser { true_m: *next },
                        None => self.complete(),
                    }
                }
            }
            Accumulator::Step(step) => {
                step.push(t_s, truth, sample);
                self.samples += 1;
                let done = match step.step_at_s() {
                    Some(at) => t_s >= at + AFTER_STEP_S,
                    None => t_s >= STEP_TIMEOUT_S,
                };
                if done {
                    self.complete();
                }
            }
            _ => {}
        }
    }

    pub fn on_tof(&mut self, sample: &TofSample) {
        let truth = sample.truth;
        let at = |t: &[f64; 3], xyz: [f64; 3]| t.iter().zip(xyz).all(|(a, b)| (a - b).abs() < 1e-6);
        let started = self.phase == Phase::WaitingForScenario
            && match self.kind {
                Kind::TofStaticNoise => truth.is_some_and(|t| (t.xyz_mm[2] - TOF_STATIC_Z_MM).abs() < 1e-9),
                Kind::TofSawtooth => truth.is_some(),
                // The sweeps' first sample: their first distance, on the axis.
                Kind::TofLinearity => {
                    truth.is_some_and(|t| at(&t.xyz_mm, [0.0, 0.0, LINEARITY_DISTANCES_MM[0]]))
                }
                Kind::TofFov => truth.is_some_and(|t| at(&t.xyz_mm, [0.0, 0.0, FOV_DISTANCES_MM[0]])),
                // Held still or by hand on hardware: every sample counts.
                Kind::TofHistogram => {
                    !self.simulated || truth.is_some_and(|t| (t.xyz_mm[2] - TOF_STATIC_Z_MM).abs() < 1e-9)
                }
                _ => false,
            };
        let Some(t_s) = self.running_at(started, sample.t_ns) else {
            return;
        };
        let layout = self.layout.as_ref();
        let done = match (&mut self.accumulator, truth, layout) {
            (Accumulator::Noise(noise), _, _) => {
                noise.push(t_s, sample);
                self.samples += 1;
                t_s >= STATIC_NOISE_S
            }
            (Accumulator::Sawtooth(sawtooth), truth, _) => {
                if let Some(t) = truth {
                    sawtooth.push(t_s, t.xyz_mm[2], sample);
                    self.samples += 1;
                }
                t_s >= SAWTOOTH_S
            }
            (Accumulator::Linearity(linearity), Some(truth), Some(layout)) => {
                linearity.push_sample(layout, &truth, sample);
                self.tof_samples += 1;
                self.samples += 1;
                self.tof_samples >= AXIAL_SWEEP_SAMPLES
            }
            (Accumulator::Fov(fov), Some(truth), Some(layout)) => {
                fov.push_sample(layout, &truth, sample);
                self.tof_samples += 1;
                self.samples += 1;
                self.tof_samples >= LATERAL_SWEEP_SAMPLES
            }
            (Accumulator::Histogram(histogram), _, Some(layout)) => {
                histogram.push_sample(layout, sample);
                self.samples = histogram.len();
                histogram.is_full()
            }
            _ => return,
        };
        if done {
            self.complete();
        }
    }

    /// Starts a waiting run when its scenario has `started`; for a running run, the sample's time on the
    /// run's clock (`None`: the sample is not part of the run).
    fn running_at(&mut self, started: bool, t_ns: u64) -> Option<f64> {
        if started {
            self.phase = Phase::Running;
        }
        (self.phase == Phase::Running).then(|| self.clock(t_ns))
    }

    /// Seconds since the run's first sample (the bridge's clock), remembered for the progress bar.
    fn clock(&mut self, t_ns: u64) -> f64 {
        let first = *self.first_t_ns.get_or_insert(t_ns);
        self.elapsed_s = seconds_since(first, t_ns);
        self.elapsed_s
    }

    fn complete(&mut self) {
        self.report = match &self.accumulator {
            Accumulator::Accuracy(acc) => Some(acc.report()),
            Accumulator::Step(step) => Some(step.report()),
            Accumulator::Noise(noise) => Some(noise.report()),
            Accumulator::Sawtooth(sawtooth) => Some(sawtooth.report()),
            Accumulator::Linearity(linearity) => Some(linearity.report()),
            Accumulator::Fov(fov) => Some(fov.report()),
            Accumulator::Histogram(histogram) => Some(histogram.report()),
            Accumulator::Rates(run) => Some(run.rates().report()),
            Accumulator::Tracking(runs) => Some(runs.table().report()),
            Accumulator::Elsewhere => None,
        };
        self.phase = Phase::Done;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use cobotsense_core::pipeline::Pipeline;
    use cobotsense_core::protocol::Message;
    use cobotsense_core::serial::parse_line;
    use cobotsense_core::sim::{Scenario, SimConfig, Simulator, Truth};

    /// Simulated samples as the bridge sends them (truth attached), from a simulator that starts in
    /// `scenario` and switches to the lab's after `switch_after` lines.
    fn feed(lab: &mut Lab, start: Scenario, switch_after: usize, lines: usize) {
        let config = SimConfig {
            seed: 3,
            sonar_scenario: start,
            tof_scenario: start,
            ..SimConfig::default()
        };
        let mut simulator = Simulator::new(config, Default::default(), layout());
        let mut pipeline = pipeline();
        for n in 0..lines {
            if n == switch_after
                && let Some(scenario) = lab.kind.scenario()
            {
                simulator.set_scenario(scenario);
            }
            let line = simulator.next_line();
            let parsed = parse_line(line.text.as_bytes()).unwrap();
            match (pipeline.sample(&parsed, line.at_ns), line.truth) {
                (Message::Hcsr04(mut sample), Truth::Sonar(truth)) => {
                    sample.truth = Some(truth);
                    lab.on_sonar(&sample);
                }
                (Message::Tof(mut sample), Truth::Tof(truth)) => {
                    sample.truth = Some(truth);
                    lab.on_tof(&sample);
                }
                _ => {}
            }
            if lab.phase == Phase::Done {
                return;
            }
        }
    }

    fn layout() -> cobotsense_core::ultrasonic::tof::Layout {
        cobotsense_core::ultrasonic::tof::TofGeometry::default()
            .layout()
            .unwrap()
    }

    fn pipeline() -> Pipeline {
        Pipeline::new(Default::default(), Default::default(), layout(), true)
    }

    /// A sonar sample with the object 0.5 m ahead, no truth (real hardware).
    fn hardware_sample() -> Hcsr04Sample {
        match pipeline().sample(&parse_line(b"HC,1,2915,2915,20").unwrap(), 0) {
            Message::Hcsr04(sample) => sample,
            other => panic!("not a sonar sample: {other:?}"),
        }
    }

    #[test]
    fn unattended_accuracy_waits_for_the_sweep_and_measures_ten_distances() {
        let mut lab = Lab::start(Kind::SonarAccuracy, true, 1.0);
        assert_eq!(lab.phase, Phase::WaitingForScenario);
        feed(&mut lab, Scenario::Static, 40, 20_000);
        assert_eq!(lab.phase, Phase::Done);
        let report = lab.report.as_ref().unwrap();
        assert_eq!(report.table.rows.len(), 10);
        let trues: Vec<&str> = report.table.rows.iter().map(|r| r[0].as_str()).collect();
        assert_eq!(trues[0], "0.1");
        assert_eq!(trues[9], "1");
        assert!((lab.progress() - 1.0).abs() < 1e-12);
    }

    #[test]
    fn unattended_step_records_five_seconds_after_the_step() {
        let mut lab = Lab::start(Kind::SonarStep, true, 1.0);
        feed(&mut lab, Scenario::Static, 10, 20_000);
        assert_eq!(lab.phase, Phase::Done);
        let report = lab.report.as_ref().unwrap();
        assert!(
            report.summary.contains("within 2ΔD of 1.0 m after the step"),
            "{}",
            report.summary
        );
        assert!(!report.summary.ends_with("never") && !report.summary.ends_with("no step seen"));
    }

    #[test]
    fn unattended_single_pair_runs_take_their_schedule() {
        for (kind, rows) in [(Kind::TofLinearity, 25), (Kind::TofFov, FOV_DISTANCES_MM.len())] {
            let mut lab = Lab::start(kind, true, 1.0);
            feed(&mut lab, Scenario::Static, 100, 200_000);
            assert_eq!(lab.phase, Phase::Done, "{kind:?}");
            assert_eq!(lab.report.as_ref().unwrap().table.rows.len(), rows, "{kind:?}");
        }
        let mut lab = Lab::start(Kind::TofHistogram, true, 1.0);
        feed(&mut lab, Scenario::Step, 100, 200_000);
        assert_eq!(lab.phase, Phase::Done);
        let report = lab.report.as_ref().unwrap();
        let records: usize = report
            .table
            .rows
            .iter()
            .map(|r| r[1].parse::<usize>().unwrap())
            .sum();
        assert_eq!(records, tof_histogram::RECORDS);
    }

    #[test]
    fn unattended_tof_runs_last_their_duration() {
        for kind in [Kind::TofStaticNoise, Kind::TofSawtooth] {
            let mut lab = Lab::start(kind, true, 1.0);
            feed(&mut lab, Scenario::Step, 100, 50_000);
            assert_eq!(lab.phase, Phase::Done, "{kind:?}");
            assert!(lab.samples > 400, "{kind:?}: {}", lab.samples);
        }
    }

    #[test]
    fn guided_accuracy_takes_ten_samples_per_distance_the_user_sets() {
        let mut lab = Lab::start(Kind::SonarAccuracy, false, 1.0);
        assert_eq!(lab.phase, Phase::WaitingForUser { true_m: 0.1 });
        let mut sample = hardware_sample();
        // Samples before "take" are not counted.
        lab.on_sonar(&sample);
        assert_eq!(lab.samples, 0);
        lab.take(0.5);
        for _ in 0..PER_STEP {
            sample.t_ns += 66_000_000;
            lab.on_sonar(&sample);
        }
        assert_eq!(lab.phase, Phase::WaitingForUser { true_m: 0.6 });
        lab.finish();
        assert_eq!(lab.phase, Phase::Done);
        assert_eq!(lab.report.as_ref().unwrap().table.rows[0][0], "0.5");
    }

    #[test]
    fn runs_that_need_truth_say_so_on_hardware() {
        let lab = Lab::start(Kind::TofSawtooth, false, 1.0);
        assert!(matches!(lab.phase, Phase::Failed(ref why) if why.contains("--simulate")));
        assert_eq!(Kind::from_name("sonar-step"), Some(Kind::SonarStep));
    }

    #[test]
    fn an_experiment_of_the_cli_does_not_start_in_the_page() {
        assert!(Kind::in_page().all(|k| k != Kind::Lighting));
        let lab = Lab::start(Kind::Lighting, true, 1.0);
        assert!(
            matches!(lab.phase, Phase::Failed(ref why) if why.contains("cobotsense experiment lighting")),
            "{:?}",
            lab.phase
        );
        assert!(!lab.is_active());
    }

    #[test]
    fn seed_002_table_1_measures_the_live_track_in_runs() {
        use cobotsense_core::experiments::tracking_table::{TRACKING_RUN_S, TRACKING_RUNS};
        use cobotsense_core::vision::Rect;
        let mut lab = Lab::start(Kind::TrackingTable, false, 1.0);
        assert!(lab.takes_track_frames());
        let mut now = 500.0;
        while lab.takes_track_frames() {
            let tracked = TrackedFrame {
                ms: 1.5,
                window: Rect::new(10, 10, 40, 90),
                on_reference: Some(now < 3000.0),
            };
            lab.on_track_frame(now, Some(tracked));
            now += 1e3 / 30.0;
        }
        assert_eq!(lab.phase, Phase::Done);
        assert_eq!(lab.progress(), 1.0);
        let csv = lab.report.as_ref().unwrap().table.to_csv();
        assert_eq!(csv.lines().count(), 1 + TRACKING_RUNS, "{csv}");
        let first: Vec<&str> = csv.lines().nth(1).unwrap().split(',').collect();
        assert_eq!(first[2..6], ["1.500", "666.7", "40", "90"], "{csv}");
        // Frames before 3 s were on the person: 2.5 s of the first run's 6.
        let accuracy: f64 = first[6].parse().unwrap();
        assert!((accuracy - 2.5 / TRACKING_RUN_S * 100.0).abs() < 1.0, "{csv}");

        // With nobody in view it fails with the reason.
        let mut lab = Lab::start(Kind::TrackingTable, true, 1.0);
        let mut now = 0.0;
        while lab.takes_track_frames() {
            lab.on_track_frame(now, None);
            now += 100.0;
        }
        assert!(
            matches!(lab.phase, Phase::Failed(ref why) if why.contains("no person")),
            "{:?}",
            lab.phase
        );
    }

    #[test]
    fn table_1_runs_on_the_views_frames_with_or_without_the_simulator() {
        for simulated in [true, false] {
            let mut lab = Lab::start(Kind::CloudRates, simulated, 1.0);
            assert!(lab.drives_cloud(), "{simulated}");
            // Sensor samples do not move it.
            lab.on_sonar(&hardware_sample());
            assert_eq!(lab.samples, 0);
            let mut now = 1000.0;
            while lab.drives_cloud() {
                if let Some(arrival) = lab.take_cloud_frame(now) {
                    lab.cloud_drawn(arrival, now + 4.0, 1.0, 3.0, 19_200);
                }
                now += 1e3 / 60.0;
            }
            assert_eq!(lab.phase, Phase::Done);
            assert_eq!(lab.progress(), 1.0);
            let csv = lab.report.as_ref().unwrap().table.to_csv();
            assert_eq!(csv.lines().count(), 8, "{csv}");
            assert!(csv.lines().nth(1).unwrap().starts_with("15,"), "{csv}");
            assert!(lab.samples > 500, "{}", lab.samples);
        }
    }
}
