// Clippy counts a module as test code by a `cfg(test)` on the module itself (`clippy.toml`).
#![cfg(test)]
use nalgebra::{Isometry3, Vector3};
use proptest::prelude::*;

use super::calibrate::{dead_times_from_known_pose_us, distances_at_mm, speed_from_known_distances_m_s};
use super::pose::{pose_from_xyz_rpy, roll_pitch_yaw_deg};
use super::*;
use crate::rng::Rng;

fn layout() -> Layout {
    TofGeometry::default().layout().unwrap()
}

/// Raw times (µs) the board would measure at `pose`, at `temp_c`, with no dead times.
fn times_at_us(layout: &Layout, pose: &Isometry3<f64>, temp_c: f64) -> [f64; PAIRS] {
    let speed_mm_us = speed_of_sound_m_s(temp_c) / 1000.0;
    distances_at_mm(layout, pose).map(|l| l / speed_mm_us)
}

fn position_error_mm(a: &Isometry3<f64>, b: &Isometry3<f64>) -> f64 {
    (a.translation.vector - b.translation.vector).norm()
}

fn angle_error_deg(a: &Isometry3<f64>, b: &Isometry3<f64>) -> f64 {
    a.rotation.angle_to(&b.rotation).to_degrees()
}

#[test]
fn facing_boards_give_roll_180() {
    let truth = pose_from_xyz_rpy([10.0, -20.0, 400.0], [180.0, 0.0, 0.0]);
    let fix = solve_distances(&layout(), &distances_at_mm(&layout(), &truth));
    assert!(fix.valid(), "{:?}", fix.problem);
    let pose = fix.emitter_from_receiver.unwrap();
    let [roll, pitch, yaw] = roll_pitch_yaw_deg(&pose.rotation.to_rotation_matrix());
    assert!(
        (roll.abs() - 180.0).abs() < 1e-6 && pitch.abs() < 1e-6 && yaw.abs() < 1e-6,
        "{roll} {pitch} {yaw}"
    );
    assert!(position_error_mm(&pose, &truth) < 1e-6);
    assert!(fix.rms_mm.unwrap() < 1e-6);
}

#[test]
fn analytic_alone_is_exact_on_exact_data() {
    let truth = pose_from_xyz_rpy([-40.0, 25.0, 300.0], [165.0, 12.0, -30.0]);
    let pose = analytic::solve(&layout(), &distances_at_mm(&layout(), &truth), 1e-6).unwrap();
    assert!(position_error_mm(&pose, &truth) < 1e-6 && angle_error_deg(&pose, &truth) < 1e-6);
}

/// A reference least-squares solver, independent of ours: Gauss-Newton on (translation, roll, pitch,
/// yaw) with a central-difference Jacobian, started from the true pose.
fn reference_least_squares(
    layout: &Layout,
    distances: &[f64; PAIRS],
    start: &Isometry3<f64>,
) -> Isometry3<f64> {
    let [r, p, y] = roll_pitch_yaw_deg(&start.rotation.to_rotation_matrix());
    let t = start.translation.vector;
    let mut params = [t.x, t.y, t.z, r, p, y];
    let pose_of = |q: &[f64; 6]| pose_from_xyz_rpy([q[0], q[1], q[2]], [q[3], q[4], q[5]]);
    let residual = |q: &[f64; 6]| {
        let predicted = distances_at_mm(layout, &pose_of(q));
        nalgebra::SVector::<f64, PAIRS>::from_fn(|k, _| predicted[k] - distances[k])
    };
    for _ in 0..50 {
        let r0 = residual(&params);
        let mut jacobian = nalgebra::SMatrix::<f64, PAIRS, 6>::zeros();
        for c in 0..6 {
            let h = if c < 3 { 1e-5 } else { 1e-6 };
            let (mut plus, mut minus) = (params, params);
            plus[c] += h;
            minus[c] -= h;
            jacobian.set_column(c, &((residual(&plus) - residual(&minus)) / (2.0 * h)));
        }
        let step = (jacobian.transpose() * jacobian)
            .cholesky()
            .unwrap()
            .solve(&(-jacobian.transpose() * r0));
        for c in 0..6 {
            params[c] += step[c];
        }
        if step.norm() < 1e-12 {
            break;
        }
    }
    pose_of(&params)
}

#[test]
fn with_the_seeds_noise_it_reaches_the_least_squares_optimum() {
    let layout = layout();
    let mut rng = Rng::new(3);
    for case in 0..50 {
        let truth = pose_from_xyz_rpy(
            [
                rng.normal() * 60.0,
                rng.normal() * 60.0,
                250.0 + rng.uniform() * 400.0,
            ],
            [
                180.0 + rng.normal() * 15.0,
                rng.normal() * 15.0,
                rng.normal() * 60.0,
            ],
        );
        let noisy = distances_at_mm(&layout, &truth).map(|l| l + rng.normal() * 0.53);
        let fix = solve_distances(&layout, &noisy);
        assert!(fix.valid(), "case {case}: {:?}", fix.problem);
        let ours = fix.emitter_from_receiver.unwrap();
        let reference = reference_least_squares(&layout, &noisy, &truth);
        let our_rms = refine::rms_mm(&layout, &noisy, &ours);
        let reference_rms = refine::rms_mm(&layout, &noisy, &reference);
        assert!(
            our_rms <= reference_rms + 1e-9,
            "case {case}: {our_rms} vs reference {reference_rms}"
        );
        assert!(position_error_mm(&ours, &reference) < 1e-3, "case {case}");
        assert!(angle_error_deg(&ours, &reference) < 1e-4, "case {case}");
    }
}

#[test]
fn covariance_predicts_the_static_scatter() {
    // Seed 003 Fig. 8's static noise experiment in simulation: std of X, Y, Z over 600 samples.
    let layout = layout();
    let truth = pose_from_xyz_rpy([0.0, 0.0, 410.0], [180.0, 0.0, 0.0]);
    let exact = distances_at_mm(&layout, &truth);
    let mut rng = Rng::new(11);
    let positions: Vec<Vector3<f64>> = (0..600)
        .map(|_| {
            let noisy = exact.map(|l| l + rng.normal() * 0.53);
            solve_distances(&layout, &noisy)
                .emitter_from_receiver
                .unwrap()
                .translation
                .vector
        })
        .collect();
    let mean = positions.iter().sum::<Vector3<f64>>() / positions.len() as f64;
    let std: Vec<f64> = (0..3)
        .map(|a| (positions.iter().map(|p| (p[a] - mean[a]).powi(2)).sum::<f64>() / 599.0).sqrt())
        .collect();
    let predicted = solve_distances(&layout, &exact).position_sigma_mm().unwrap();
    for axis in 0..3 {
        let ratio = std[axis] / predicted[axis];
        assert!(
            (0.85..1.15).contains(&ratio),
            "axis {axis}: measured {} predicted {}",
            std[axis],
            predicted[axis]
        );
    }
}

/// 0 -> 1 -> 0 over `2 · travel_s`, repeating (the seed's sawtooth as a triangle wave).
fn triangle(t_s: f64, travel_s: f64) -> f64 {
    let phase = (t_s / travel_s).rem_euclid(2.0);
    if phase < 1.0 { phase } else { 2.0 - phase }
}

/// 1200 samples at 60 Hz of the receiver at `truth_at(t_s)`, σ = 0.53 mm noise, with one-period jumps
/// on random channels (probability per channel and sample). Returns each sample's pose (`None` when
/// invalid) and how many jumps were injected.
fn track_with_jumps(
    truth_at: impl Fn(f64) -> Isometry3<f64>,
    jump_probability: f64,
    unwrap: bool,
) -> (Vec<Option<Isometry3<f64>>>, usize) {
    let layout = layout();
    let mut solver = TofSolver::new(layout.clone(), unwrap);
    let mut noise = Rng::new(5);
    let mut jumps_rng = Rng::new(6);
    let period_us = 1e6 / layout.carrier_hz;
    let mut jumps = 0;
    let poses = (0..1200)
        .map(|n| {
            let t_s = f64::from(n) / 60.0;
            let mut times =
                times_at_us(&layout, &truth_at(t_s), 20.0).map(|t| t + noise.normal() * 0.53 / 0.3432);
            for time in times.iter_mut() {
                if jumps_rng.chance(jump_probability) {
                    *time += period_us;
                    jumps += 1;
                }
            }
            let fix = solver.solve(&times, Some(20.0), t_s);
            fix.emitter_from_receiver.filter(|_| fix.valid())
        })
        .collect();
    (poses, jumps)
}

/// Seed 003's sawtooth: z = 300..500 mm at `speed_mm_s`.
fn sawtooth(speed_mm_s: f64) -> impl Fn(f64) -> Isometry3<f64> {
    move |t_s| {
        pose_from_xyz_rpy(
            [5.0, -3.0, 300.0 + 200.0 * triangle(t_s, 200.0 / speed_mm_s)],
            [180.0, 2.0, 10.0],
        )
    }
}

/// Samples whose pose differs from the jump-free run's by more than 1 µm (or is missing), once the
/// jump history has its first samples (133 ms at 60 Hz: before, a jumped sample stands alone).
fn disturbed_samples(with: &[Option<Isometry3<f64>>], without: &[Option<Isometry3<f64>>]) -> usize {
    with.iter()
        .zip(without)
        .skip(history::HISTORY)
        .filter(|(a, b)| match (a, b) {
            (Some(a), Some(b)) => position_error_mm(a, b) > 1e-3,
            _ => true,
        })
        .count()
}

#[test]
fn one_period_jumps_are_corrected_within_and_beyond_the_seeds_speed_limit() {
    for speed_mm_s in [150.0, 240.0, 600.0, 2000.0] {
        let (clean, _) = track_with_jumps(sawtooth(speed_mm_s), 0.0, true);
        assert!(
            clean.iter().all(Option::is_some),
            "{speed_mm_s} mm/s: jump-free run has invalid samples"
        );
        let (jumpy, jumps) = track_with_jumps(sawtooth(speed_mm_s), 0.01, true);
        assert!(jumps > 80, "{jumps}");
        let disturbed = disturbed_samples(&jumpy, &clean);
        assert_eq!(
            disturbed, 0,
            "{speed_mm_s} mm/s: {disturbed} of 1200 samples not corrected ({jumps} jumps)"
        );
    }
    let (clean, _) = track_with_jumps(sawtooth(150.0), 0.0, false);
    let (uncorrected, _) = track_with_jumps(sawtooth(150.0), 0.01, false);
    assert!(
        disturbed_samples(&uncorrected, &clean) > 50,
        "jumps must matter without the correction"
    );
}

/// Within five of the fix's own one-sigma (position and rotation) of the truth.
fn within_noise(fix: &TofFix, truth: &Isometry3<f64>) -> bool {
    let (Some(pose), Some(covariance)) = (fix.emitter_from_receiver, fix.covariance) else {
        return false;
    };
    let rotation_sigma_deg = (0..3)
        .map(|d| covariance[(d, d)])
        .sum::<f64>()
        .sqrt()
        .to_degrees();
    let position_sigma_mm = (3..6).map(|d| covariance[(d, d)]).sum::<f64>().sqrt();
    position_error_mm(&pose, truth) < 5.0 * position_sigma_mm + 1e-3
        && angle_error_deg(&pose, truth) < 5.0 * rotation_sigma_deg + 1e-3
}

#[test]
fn a_first_sample_jump_is_flagged_or_left_as_measured() {
    // No history to predict from: only the nine-channel residual can tell, and the correction may not
    // make anything worse. Nothing is moved on a sample alone: a channel moved back could leave a
    // second jump absorbed in a wrong pose. A jumped sample that no longer fits (invalid) stays
    // invalid, one that still fits stays what --no-unwrap gives.
    let layout = layout();
    let period_us = 1e6 / layout.carrier_hz;
    let mut noise = Rng::new(17);
    let poses: Vec<Isometry3<f64>> = (0..300)
        .map(|_| {
            pose_from_xyz_rpy(
                [
                    noise.normal() * 60.0,
                    noise.normal() * 60.0,
                    100.0 + noise.uniform() * 600.0,
                ],
                [
                    180.0 + noise.normal() * 10.0,
                    noise.normal() * 10.0,
                    noise.uniform() * 360.0,
                ],
            )
        })
        .collect();
    let (mut flagged, mut as_measured) = (0, 0);
    for truth in &poses {
        for noise_mm in [0.0, 0.53] {
            let clean = times_at_us(&layout, truth, 20.0).map(|t| t + noise.normal() * noise_mm / 0.3432);
            for k in 0..PAIRS {
                for sign in [1.0, -1.0] {
                    let mut times = clean;
                    times[k] += sign * period_us;
                    let fix = TofSolver::new(layout.clone(), true).solve(&times, Some(20.0), 0.0);
                    let measured = TofSolver::new(layout.clone(), false).solve(&times, Some(20.0), 0.0);
                    assert_eq!(fix.valid(), measured.valid());
                    assert_eq!(fix.corrected_periods, [0; PAIRS]);
                    assert_eq!(fix.rms_mm, measured.rms_mm);
                    if fix.valid() {
                        as_measured += 1;
                    } else {
                        flagged += 1;
                    }
                }
            }
        }
    }
    println!(
        "first-sample jumps (300 poses, noise 0 and 0.53 mm, every channel, both signs): {flagged} flagged, {as_measured} valid as measured"
    );
    assert!(
        flagged > 100 * as_measured,
        "{flagged} flagged, {as_measured} as measured"
    );
    // Seed-noise samples with no jump stay valid and untouched.
    let truth = &poses[0];
    for _ in 0..200 {
        let times = times_at_us(&layout, truth, 20.0).map(|t| t + noise.normal() * 0.53 / 0.3432);
        let fix = TofSolver::new(layout.clone(), true).solve(&times, Some(20.0), 0.0);
        assert!(fix.valid() && within_noise(&fix, truth), "{:?}", fix.problem);
        assert_eq!(fix.corrected_periods, [0; PAIRS]);
    }
}

#[test]
fn the_board_turned_away_is_flagged() {
    let layout = layout();
    let turned = pose_from_xyz_rpy([0.0, 0.0, 400.0], [0.0, 0.0, 0.0]);
    let fix = solve_distances(&layout, &distances_at_mm(&layout, &turned));
    assert_eq!(fix.problem, Some(TofProblem::FacingAway));
}

#[test]
fn the_parts_pose_composes_the_mounting_transforms() {
    // T^EB: the emitter board's origin at x = +100 mm in part E's frame.
    let geometry = TofGeometry {
        part_e_from_emitter: Some([1., 0., 0., 100., 0., 1., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1.]),
        ..TofGeometry::default()
    };
    let layout = geometry.layout().unwrap();
    let truth = pose_from_xyz_rpy([10.0, -5.0, 400.0], [175.0, 3.0, 20.0]);
    let fix = solve_distances(&layout, &distances_at_mm(&layout, &truth));
    let (board, parts) = (
        fix.emitter_from_receiver.unwrap(),
        fix.part_e_from_part_r.unwrap(),
    );
    let offset = parts.translation.vector - board.translation.vector;
    assert!((offset - Vector3::new(100.0, 0.0, 0.0)).norm() < 1e-9, "{offset}");
    assert!(angle_error_deg(&parts, &board) < 1e-9);
    // T^CR acts on the receiver side: 50 mm along the receiver's own z.
    let geometry = TofGeometry {
        receiver_from_part_r: Some([1., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1., 50., 0., 0., 0., 1.]),
        ..TofGeometry::default()
    };
    let fix = solve_distances(&geometry.layout().unwrap(), &distances_at_mm(&layout, &truth));
    let (board, parts) = (
        fix.emitter_from_receiver.unwrap(),
        fix.part_e_from_part_r.unwrap(),
    );
    let expected = board.translation.vector + board.rotation * Vector3::new(0.0, 0.0, 50.0);
    assert!((parts.translation.vector - expected).norm() < 1e-9);
}

#[test]
fn one_period_jumps_are_corrected_while_tilting_and_turning() {
    // ±20° triangles at 400 mm: a reversal of a tilt changes the channels differently, which the
    // prediction misses; tilts are handled up to 70°/s (1.2° per sample), turns about the axis to
    // 900°/s (15° per sample). At 100°/s of tilt some reversals already move a clean channel.
    let cases = [(0, 70.0), (1, 70.0), (2, 900.0)];
    for (axis, rate_deg_s) in cases {
        let turning = move |t_s: f64| {
            let mut rpy = [180.0, 0.0, 0.0];
            rpy[axis] += 40.0 * triangle(t_s, 40.0 / rate_deg_s) - 20.0;
            pose_from_xyz_rpy([5.0, -3.0, 400.0], rpy)
        };
        let (clean, _) = track_with_jumps(turning, 0.0, true);
        assert!(
            clean.iter().all(Option::is_some),
            "axis {axis}: jump-free run has invalid samples"
        );
        let (jumpy, jumps) = track_with_jumps(turning, 0.01, true);
        assert!(jumps > 80, "{jumps}");
        let disturbed = disturbed_samples(&jumpy, &clean);
        assert_eq!(
            disturbed, 0,
            "axis {axis} at {rate_deg_s}°/s: {disturbed} samples not corrected"
        );
    }
    // At 100°/s of tilt the reversals start to blur the history: a few samples are flagged (never
    // passed on wrong), in the jump-free run as well.
    for axis in [0, 1] {
        let turning = move |t_s: f64| {
            let mut rpy = [180.0, 0.0, 0.0];
            rpy[axis] += 40.0 * triangle(t_s, 40.0 / 100.0) - 20.0;
            pose_from_xyz_rpy([5.0, -3.0, 400.0], rpy)
        };
        let (plain, _) = track_with_jumps(turning, 0.0, false);
        let (clean, _) = track_with_jumps(turning, 0.0, true);
        let (jumpy, _) = track_with_jumps(turning, 0.01, true);
        let (flagged, disturbed) = (
            disturbed_samples(&clean, &plain),
            disturbed_samples(&jumpy, &plain),
        );
        println!(
            "100°/s about axis {axis}: {flagged} of 1200 jump-free samples flagged, {disturbed} with 1 % jumps"
        );
        assert!(
            flagged <= 5 && disturbed <= 10,
            "{flagged} flagged, {disturbed} disturbed"
        );
        // A valid sample that differs from the jump-free solve is what --no-unwrap gives too.
        let (uncorrected, _) = track_with_jumps(turning, 0.01, false);
        let same = |a: &Isometry3<f64>, b: &Option<Isometry3<f64>>| {
            b.is_some_and(|b| position_error_mm(a, &b) < 1e-3)
        };
        for ((corrected, clean), uncorrected) in jumpy.iter().zip(&plain).zip(&uncorrected) {
            if let Some(pose) = corrected {
                assert!(same(pose, clean) || same(pose, uncorrected));
            }
        }
    }
}

#[test]
fn a_5_sigma_residual_limit_would_pass_most_single_jumps() {
    // Why MAX_RMS_SIGMAS is 2: one channel one period off, noise-free, 300 random poses at
    // 100-700 mm, every channel and both signs. The face-on pose then fits with 0.04-3.8 mm RMS.
    let layout = layout();
    let wavelength_mm = speed_of_sound_m_s(20.0) * 1e3 / layout.carrier_hz;
    let mut rng = Rng::new(17);
    let (mut cases, mut within_5_sigma, mut valid) = (0, 0, 0);
    let mut worst_mm: f64 = 0.0;
    for _ in 0..300 {
        let truth = pose_from_xyz_rpy(
            [
                rng.normal() * 60.0,
                rng.normal() * 60.0,
                100.0 + rng.uniform() * 600.0,
            ],
            [
                180.0 + rng.normal() * 10.0,
                rng.normal() * 10.0,
                rng.uniform() * 360.0,
            ],
        );
        let exact = distances_at_mm(&layout, &truth);
        for k in 0..PAIRS {
            for sign in [1.0, -1.0] {
                let mut distances = exact;
                distances[k] += sign * wavelength_mm;
                let fix = solve_distances(&layout, &distances);
                cases += 1;
                let facing = matches!(fix.problem, None | Some(TofProblem::Inconsistent { .. }));
                if facing
                    && fix
                        .rms_mm
                        .is_some_and(|rms| rms <= 5.0 * layout.distance_sigma_mm)
                {
                    within_5_sigma += 1;
                    worst_mm = worst_mm.max(position_error_mm(&fix.emitter_from_receiver.unwrap(), &truth));
                }
                valid += usize::from(fix.valid());
            }
        }
    }
    println!(
        "{cases} single jumps: {within_5_sigma} within 5σ ({worst_mm:.0} mm off at worst), {valid} valid at 2σ"
    );
    assert_eq!((cases, within_5_sigma, valid), (5400, 4379, 15));
}

#[test]
fn calibration_recovers_speed_and_dead_times() {
    let layout = layout();
    let pose = pose_from_xyz_rpy([0.0, 0.0, 350.0], [180.0, 0.0, 0.0]);
    let times = times_at_us(&layout, &pose, 27.0);
    let distances = distances_at_mm(&layout, &pose);
    let speed = speed_from_known_distances_m_s(&[(times, distances)]).unwrap();
    assert!((speed - speed_of_sound_m_s(27.0)).abs() < 1e-9);
    let dead = [3.0, 3.5, 4.0, 2.0, 2.5, 3.0, 1.0, 1.5, 2.0];
    let raw: Vec<[f64; PAIRS]> = (0..4)
        .map(|_| std::array::from_fn(|k| times[k] + dead[k]))
        .collect();
    let found = dead_times_from_known_pose_us(&layout, &raw, &pose, speed).unwrap();
    for k in 0..PAIRS {
        assert!((found[k] - dead[k]).abs() < 1e-9);
    }
}

#[test]
fn impossible_and_degenerate_inputs_are_flagged() {
    let layout = layout();
    let mut times = times_at_us(
        &layout,
        &pose_from_xyz_rpy([0.0, 0.0, 300.0], [180.0, 0.0, 0.0]),
        20.0,
    );
    times[4] = 0.0;
    let fix = TofSolver::new(layout.clone(), true).solve(&times, None, 0.0);
    assert_eq!(fix.problem, Some(TofProblem::BadTime { pair: 22 }));
    // Distances no rigid pose can have: one pair far longer than the rest.
    let mut distances = distances_at_mm(&layout, &pose_from_xyz_rpy([0.0, 0.0, 300.0], [180.0, 0.0, 0.0]));
    distances[0] += 60.0;
    assert!(matches!(
        solve_distances(&layout, &distances).problem,
        Some(TofProblem::Inconsistent { .. })
    ));
    assert!(!solve_distances(&layout, &[1.0; PAIRS]).valid());
}

fn assert_no_nan(fix: &TofFix) -> Result<(), TestCaseError> {
    let pose_values = fix
        .emitter_from_receiver
        .map(|p| pose::row_major(&p))
        .unwrap_or_default();
    prop_assert!(pose_values.iter().all(|v| v.is_finite()));
    prop_assert!(fix.rms_mm.is_none_or(f64::is_finite));
    prop_assert!(fix.distances_mm.is_none_or(|d| d.iter().all(|v| v.is_finite())));
    prop_assert!(!fix.valid() || fix.emitter_from_receiver.is_some());
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn noiseless_poses_are_recovered_exactly(
        x in -150.0f64..150.0, y in -150.0f64..150.0, z in 80.0f64..700.0,
        roll in 140.0f64..220.0, pitch in -40.0f64..40.0, yaw in -180.0f64..180.0,
    ) {
        let layout = layout();
        let truth = pose_from_xyz_rpy([x, y, z], [roll, pitch, yaw]);
        let fix = TofSolver::new(layout.clone(), true).solve(&times_at_us(&layout, &truth, 20.0), None, 0.0);
        prop_assert!(fix.valid(), "{:?}", fix.problem);
        let pose = fix.emitter_from_receiver.unwrap();
        prop_assert!(position_error_mm(&pose, &truth) < 0.1);
        prop_assert!(angle_error_deg(&pose, &truth) < 0.05);
    }

    #[test]
    fn any_layout_works_noiseless(
        points in proptest::array::uniform6(proptest::array::uniform2(-40.0f64..40.0)),
        z in 150.0f64..500.0, roll in 150.0f64..210.0, yaw in -90.0f64..90.0,
    ) {
        let emitters = [0, 1, 2].map(|i| [points[i][0], points[i][1], 0.0]);
        let receivers = [3, 4, 5].map(|i| [points[i][0], points[i][1], 0.0]);
        let geometry = TofGeometry { emitters_mm: Some(emitters), receivers_mm: Some(receivers), ..TofGeometry::default() };
        let Ok(layout) = geometry.layout() else { return Ok(()) };
        // Keep well-shaped triangles: sliver triangles are ill-conditioned whatever the solver.
        let area = |t: &[nalgebra::Point3<f64>; 3]| (t[1] - t[0]).cross(&(t[2] - t[0])).norm() / 2.0;
        prop_assume!(area(&layout.emitters) > 300.0 && area(&layout.receivers) > 300.0);
        let truth = pose_from_xyz_rpy([10.0, -5.0, z], [roll, 5.0, yaw]);
        let fix = solve_distances(&layout, &distances_at_mm(&layout, &truth));
        prop_assert!(fix.valid(), "{:?}", fix.problem);
        prop_assert!(position_error_mm(&fix.emitter_from_receiver.unwrap(), &truth) < 0.1);
    }

    #[test]
    fn arbitrary_times_never_give_nan_or_panic(
        times in proptest::array::uniform9(proptest::num::f64::ANY),
        temp in proptest::option::of(proptest::num::f64::ANY),
    ) {
        let mut solver = TofSolver::new(layout(), true);
        assert_no_nan(&solver.solve(&times, temp, 0.0))?;
        assert_no_nan(&solver.solve(&times, temp, 1.0 / 60.0))?;
    }

    #[test]
    fn arbitrary_geometry_is_refused_or_solved_without_nan(
        points in proptest::array::uniform6(proptest::array::uniform3(proptest::num::f64::ANY)),
        distances in proptest::array::uniform9(0.0f64..1000.0),
    ) {
        let geometry = TofGeometry {
            emitters_mm: Some([points[0], points[1], points[2]]),
            receivers_mm: Some([points[3], points[4], points[5]]),
            ..TofGeometry::default()
        };
        if let Ok(layout) = geometry.layout() {
            assert_no_nan(&solve_distances(&layout, &distances))?;
        }
    }

    #[test]
    fn plausible_random_times_never_give_nan(times in proptest::array::uniform9(1.0f64..3000.0)) {
        assert_no_nan(&TofSolver::new(layout(), true).solve(&times, None, 0.0))?;
    }
}

#[test]
fn refinement_converges_in_a_few_iterations() {
    let layout = layout();
    let mut rng = Rng::new(9);
    let mut iterations = Vec::new();
    for _ in 0..200 {
        let truth = pose_from_xyz_rpy(
            [
                rng.normal() * 40.0,
                rng.normal() * 40.0,
                300.0 + rng.uniform() * 300.0,
            ],
            [180.0, 5.0, 20.0],
        );
        let noisy = distances_at_mm(&layout, &truth).map(|l| l + rng.normal() * 0.53);
        let initial = analytic::solve(&layout, &noisy, f64::INFINITY).unwrap();
        let refined = refine::refine(&layout, &noisy, initial);
        assert!(refined.converged);
        iterations.push(refined.iterations);
    }
    iterations.sort();
    let median = iterations[iterations.len() / 2];
    assert!(
        median <= 4,
        "median {median} iterations, max {:?}",
        iterations.last()
    );
}
