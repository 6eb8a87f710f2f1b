//! The figures docs/ultrasonic.md quotes, computed: the seeds' experiments run exactly as
//! `cobotsense experiment` runs them (the simulator through the parser and the pipeline, default
//! sensors, seed 1), the TOF board's static noise from its covariance, and the speed-of-sound and
//! wavelength figures.
#![cfg(not(target_arch = "wasm32"))]
#![cfg(test)]

use cobotsense_core::experiments::{
    Kind, Report, SimulatedRun, SonarAccuracy, TofStaticNoise, sonar_accuracy, sonar_step, tof_noise,
};
use cobotsense_core::ultrasonic::sound::{SEED_000_SPEED_M_S, speed_of_sound_m_s};
use cobotsense_core::ultrasonic::tof::calibrate::distances_at_mm;
use cobotsense_core::ultrasonic::tof::pose::pose_from_xyz_rpy;
use cobotsense_core::ultrasonic::tof::{TofGeometry, solve_distances};

/// The simulator and pipeline of `cobotsense experiment KIND --seed SEED`.
fn run(kind: Kind, seed: u64) -> SimulatedRun {
    SimulatedRun::with_default_sensors(kind, seed).expect("the default sensors")
}

fn sonar_accuracy(seed: u64) -> SonarAccuracy {
    sonar_accuracy::simulate(&mut run(Kind::SonarAccuracy, seed)).expect("runs")
}

fn sonar_step(seed: u64) -> Report {
    sonar_step::simulate(&mut run(Kind::SonarStep, seed)).expect("runs")
}

fn tof_static_noise(seed: u64) -> TofStaticNoise {
    tof_noise::simulate(&mut run(Kind::TofStaticNoise, seed)).expect("runs")
}

/// `value` to one decimal.
fn one_decimal(value: f64) -> f64 {
    (value * 10.0).round() / 10.0
}

#[test]
fn speed_of_sound_and_wavelength() {
    assert_eq!((speed_of_sound_m_s(20.0) * 100.0).round() / 100.0, 343.21);
    // Seed 000's fixed 343 m/s under-reads distances by 1.7 % at 30 °C and 2.5 % at 35 °C.
    let short_by_pct = |temp_c: f64| 100.0 * (1.0 - SEED_000_SPEED_M_S / speed_of_sound_m_s(temp_c));
    assert_eq!(one_decimal(short_by_pct(30.0)), 1.7);
    assert_eq!(one_decimal(short_by_pct(35.0)), 2.5);
    // λ = v/f at 40 kHz: 8.58 mm at 20 °C; the seed's λ/2 per sample at 60 Hz is 240 mm/s with its
    // 8 mm, 257 mm/s with the true λ.
    let wavelength_mm = speed_of_sound_m_s(20.0) * 1e3 / 40_000.0;
    assert_eq!((wavelength_mm * 100.0).round() / 100.0, 8.58);
    assert_eq!((8.0 / 2.0 * 60.0_f64).round(), 240.0);
    assert_eq!((wavelength_mm / 2.0 * 60.0).round(), 257.0);
}

#[test]
fn static_noise_of_the_tof_board() {
    // Covariance of the fit at σ = 0.53 mm per distance, the receiver facing the emitters.
    let layout = TofGeometry::default().layout().expect("default layout");
    let sigma_at = |x_mm: f64, z_mm: f64| {
        let truth = pose_from_xyz_rpy([x_mm, 0.0, z_mm], [180.0, 0.0, 0.0]);
        solve_distances(&layout, &distances_at_mm(&layout, &truth))
            .position_sigma_mm()
            .expect("solved")
            .map(|s| (s * 100.0).round() / 100.0)
    };
    assert_eq!(sigma_at(0.0, 400.0), [3.62, 3.62, 0.18]);
    assert_eq!(sigma_at(0.0, 410.0), [3.71, 3.71, 0.18]);
    // 20 mm to the side (the /ws example in docs/protocol.md), z is worse conditioned.
    assert_eq!(sigma_at(20.0, 400.0), [3.63, 3.63, 0.25]);
    // `cobotsense experiment tof-static-noise` (seed 1): 599 of 600 samples valid.
    let noise = tof_static_noise(1);
    let on_axis = &noise.poses()[0];
    let std = on_axis.stats().map(|(_, std)| (std * 100.0).round() / 100.0);
    // 599 of the 600 samples valid: the fourth has a channel a period off and comes before the history
    // holds the eight samples it predicts from, so it is flagged (`Inconsistent`), not corrected.
    assert_eq!(on_axis.len(), 599);
    assert_eq!(std, [3.76, 3.43, 0.18]);
}

#[test]
fn the_sonar_experiments() {
    // `cobotsense experiment sonar-accuracy`: the mean within 1.4 mm of the truth at 0.2-1.0 m
    // (nothing valid at 0.1 m), while seed 000's eq. 3 reads 0.04-0.19 m.
    let accuracy = sonar_accuracy(1);
    let summary = accuracy.report().summary;
    assert!(
        summary.contains("worst |mean - true| = 1.4 mm") && summary.contains("no valid pair at 0.1 m"),
        "{summary}"
    );
    let eq3_m: Vec<f64> = accuracy
        .steps()
        .iter()
        .flat_map(|step| step.valid.iter().map(|v| v.2))
        .collect();
    let (low, high) = eq3_m
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(lo, hi), v| (lo.min(*v), hi.max(*v)));
    assert_eq!(
        ((low * 100.0).round() / 100.0, (high * 100.0).round() / 100.0),
        (0.04, 0.19)
    );
    // `experiment sonar-step`, seeds 1, 2, 3.
    for (seed, update_ms) in [(1, "61.9"), (2, "60.7"), (3, "61.1")] {
        let summary = sonar_step(seed).summary;
        assert!(
            summary.contains(&format!("mean update time {update_ms} ms")) && summary.contains("0 ms"),
            "{summary}"
        );
    }
}

/// Noise alone leaves a residual RMS above `rms_sigmas`·σ (nine distances, six unknowns:
/// 9·RMS²/σ² is χ² with 3 degrees of freedom) with this probability.
fn residual_above(rms_sigmas: f64) -> f64 {
    // Survival of χ²₃ at x: erfc(√(x/2)) + √(2x/π)·e^(-x/2).
    let x = 9.0 * rms_sigmas * rms_sigmas;
    let erfc = |z: f64| {
        // Abramowitz & Stegun 7.1.26 (|error| < 1.5e-7), good enough for a probability to quote.
        let t = 1.0 / (1.0 + 0.327_591_1 * z);
        let poly = t
            * (0.254_829_592
                + t * (-0.284_496_736 + t * (1.421_413_741 + t * (-1.453_152_027 + t * 1.061_405_429))));
        poly * (-z * z).exp()
    };
    erfc((x / 2.0).sqrt()) + (2.0 * x / std::f64::consts::PI).sqrt() * (-x / 2.0).exp()
}

#[test]
fn residual_probabilities() {
    // "independent noise exceeds 1σ RMS in 3 % of samples", "over 2σ with probability 1e-7",
    // "1.5σ: 1.5e-4".
    assert_eq!((residual_above(1.0) * 1000.0).round() / 1000.0, 0.029);
    assert!(
        (residual_above(2.0) / 1e-7 - 0.75).abs() < 0.05,
        "{}",
        residual_above(2.0)
    );
    assert!(
        (residual_above(1.5) / 1e-4 - 1.5).abs() < 0.1,
        "{}",
        residual_above(1.5)
    );
}
