//! The TOF jump correction never makes a pose worse (issue 18 §1), over random sequences of
//! samples: independent poses, boards held still or moving at 150 and 400 mm/s, joined by teleports,
//! lost lines, counter restarts and time gaps, with seed noise or none and one-period jumps on any
//! channels. The reference is `--no-unwrap` on the same times and the solve of the jump-free times.
#![cfg(not(target_arch = "wasm32"))]
#![cfg(test)]

mod judge;
mod scenario;

use cobotsense_core::rng::Rng;
use cobotsense_core::ultrasonic::tof::{Layout, PAIRS, TofFix, TofGeometry};
use judge::{Judged, angle_error_deg, position_error_mm, same_pose, solve_all, valid_and_wrong};
use proptest::prelude::*;
use scenario::{Entry, JumpSpec, Motion, SEED_NOISE_MM, Segment, Volume, rows};

fn layout() -> Layout {
    TofGeometry::default()
        .layout()
        .expect("the default geometry is valid")
}

/// Rows of independent random poses (the bug report's log: every sample far from the last), one per
/// segment, joined as one recording (next counter, next sample time).
fn independent_poses(count: usize, seed: u64) -> Vec<Segment> {
    let mut rng = Rng::new(seed);
    (0..count)
        .map(|_| Segment {
            motion: Motion::Isolated,
            volume: Volume::ALL,
            entry: Entry::Teleport,
            rows: 1,
            start: std::array::from_fn(|_| rng.uniform()),
            heading: [0.0; 6],
            speed_fraction: 0.0,
            jumps: Vec::new(),
        })
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, failure_persistence: None, ..ProptestConfig::default() })]

    /// No row is valid and wrong unless its jumped distances themselves fit a wrong pose (then
    /// `--no-unwrap` is valid and wrong on it too: nothing in the sample tells, and a history that
    /// disagrees with such a sample cannot tell a jump from the board carried elsewhere).
    #[test]
    fn the_correction_never_makes_a_row_valid_and_wrong(
        segments in scenario::segments(),
        noisy: bool,
        noise_seed: u64,
    ) {
        let noise_mm = if noisy { SEED_NOISE_MM } else { 0.0 };
        let judged = solve_all(&layout(), &rows(&layout(), &segments, noise_mm, noise_seed));
        for (n, row) in judged.iter().enumerate() {
            if valid_and_wrong(&row.default, row) {
                prop_assert!(
                    valid_and_wrong(&row.no_unwrap, row),
                    "row {n} ({:?}, row {} of its segment, at {:.0?} mm), jumps {:?}: default {:?} periods {:?} is {:.1} mm off, --no-unwrap {:?}",
                    row.row.motion, row.row.index, row.row.truth.translation.vector, row.row.jumped, row.default.problem,
                    row.default.corrected_periods, position_error_mm(&row.default, &row.row.truth).unwrap_or(f64::NAN),
                    row.no_unwrap.problem,
                );
            }
        }
    }

    /// Noise-free independent poses: every row valid and exactly what `--no-unwrap` gives.
    #[test]
    fn noise_free_independent_poses_are_solved_as_without_the_correction(seed: u64) {
        let judged = solve_all(&layout(), &rows(&layout(), &independent_poses(40, seed), 0.0, 0));
        for (n, row) in judged.iter().enumerate() {
            prop_assert!(row.default.valid(), "row {n}: {:?}", row.default.problem);
            prop_assert!(same_pose(&row.default, &row.no_unwrap), "row {n}");
            prop_assert!(position_error_mm(&row.default, &row.row.truth).unwrap_or(f64::INFINITY) < 0.1);
            prop_assert!(angle_error_deg(&row.default, &row.row.truth).unwrap_or(f64::INFINITY) < 0.05);
        }
    }
}

/// The bug report's log: recordings joined (a board carried elsewhere, at the next counter value and
/// sample time), moving fast, noise-free, no jumps. Every row solves exactly, as without the
/// correction; before, rows 100-300 mm off were marked valid with residuals of 0.07-0.17 mm.
#[test]
fn joined_recordings_are_solved_as_without_the_correction() {
    let mut rng = Rng::new(21);
    let segments: Vec<Segment> = (0..40)
        .map(|_| Segment {
            motion: Motion::Moving(400.0),
            volume: Volume::ALL,
            entry: Entry::Teleport,
            rows: 30,
            start: std::array::from_fn(|_| rng.uniform()),
            heading: std::array::from_fn(|_| rng.normal()),
            speed_fraction: rng.uniform(),
            jumps: Vec::new(),
        })
        .collect();
    let judged = solve_all(&layout(), &rows(&layout(), &segments, 0.0, 0));
    for (n, row) in judged.iter().enumerate() {
        assert!(row.no_unwrap.valid(), "row {n}: {:?}", row.no_unwrap.problem);
        assert!(
            row.default.valid() && same_pose(&row.default, &row.no_unwrap),
            "row {n}: {:?} {:?}",
            row.default.problem,
            row.default.corrected_periods
        );
    }
}

/// Valid with a residual noise alone gives (1σ RMS).
fn fits_within_noise(fix: &TofFix) -> bool {
    fix.valid() && fix.rms_mm.is_some_and(|rms| rms <= SEED_NOISE_MM)
}

fn median(mut values: Vec<f64>) -> f64 {
    values.sort_by(f64::total_cmp);
    values[values.len() / 2]
}

#[test]
fn with_seed_noise_independent_poses_keep_the_median_error_without_the_correction() {
    let judged = solve_all(
        &layout(),
        &rows(&layout(), &independent_poses(3000, 7), SEED_NOISE_MM, 8),
    );
    let errors = |pick: fn(&Judged) -> &TofFix| {
        judged
            .iter()
            .filter(|row| pick(row).valid())
            .filter_map(|row| position_error_mm(pick(row), &row.row.truth))
            .collect::<Vec<f64>>()
    };
    let (default, no_unwrap) = (errors(|row| &row.default), errors(|row| &row.no_unwrap));
    let different = judged
        .iter()
        .filter(|row| {
            !same_pose(&row.default, &row.no_unwrap) || row.default.valid() != row.no_unwrap.valid()
        })
        .count();
    let (median_default, median_no_unwrap) = (median(default.clone()), median(no_unwrap.clone()));
    println!(
        "3000 independent poses, σ = 0.53 mm: median error {median_default:.3} mm (default, {} valid) vs {median_no_unwrap:.3} mm (--no-unwrap, {} valid); {different} rows differ",
        default.len(),
        no_unwrap.len()
    );
    assert!((median_default - median_no_unwrap).abs() <= 0.01 * median_no_unwrap);
    assert!(
        default.len() * 100 >= no_unwrap.len() * 99,
        "{} of {} valid",
        default.len(),
        no_unwrap.len()
    );
}

/// Straight-line motion at `speed_mm_s` in a random direction, turning at a tenth of it in °/s,
/// bouncing off the edges of seed 003's working volume, 20 s at 60 Hz, 1 % of the channels jumped by
/// a period (up, as a late threshold does).
fn moving_with_sparse_jumps(speed_mm_s: f64, seed: u64) -> Vec<Segment> {
    let mut rng = Rng::new(seed);
    let rows = 1200;
    let jumps = (0..rows)
        .filter_map(|row| {
            let channels = (0..PAIRS)
                .filter(|_| rng.chance(0.01))
                .fold(0u16, |mask, k| mask | 1 << k);
            (channels != 0).then_some(JumpSpec {
                row,
                channels,
                upward: 0x1ff,
            })
        })
        .collect();
    vec![Segment {
        motion: Motion::Moving(speed_mm_s),
        volume: Volume::WORKING,
        entry: Entry::Teleport,
        rows,
        start: [0.5, 0.5, 0.45, 0.5, 0.5, 0.5],
        heading: std::array::from_fn(|_| rng.normal()),
        speed_fraction: 1.0,
        jumps,
    }]
}

#[test]
fn jumped_rows_on_continuous_trajectories_stay_valid_and_corrected() {
    for speed_mm_s in [150.0, 400.0] {
        for seed in 1..=3 {
            let judged = solve_all(
                &layout(),
                &rows(
                    &layout(),
                    &moving_with_sparse_jumps(speed_mm_s, seed),
                    SEED_NOISE_MM,
                    seed,
                ),
            );
            let jumped: Vec<&Judged> = judged.iter().filter(|row| row.row.jumped != [0; PAIRS]).collect();
            assert!(jumped.len() > 80, "{}", jumped.len());
            // At the far corners of the volume (650 mm out, 170 mm aside) the noisy jump-free solve
            // itself sometimes fits the board turned away: such rows have nothing to correct to.
            // The history needs its first samples (133 ms) before it corrects.
            let solvable: Vec<&Judged> = judged
                .iter()
                .skip(cobotsense_core::ultrasonic::tof::history::HISTORY)
                .filter(|row| row.reference.valid())
                .collect();
            assert!(
                solvable.len() * 100 >= judged.len() * 98,
                "{} of {} rows solvable",
                solvable.len(),
                judged.len()
            );
            let mut hidden = 0;
            for (n, row) in solvable.iter().enumerate() {
                if fits_within_noise(&row.no_unwrap) && valid_and_wrong(&row.no_unwrap, row) {
                    // The jumped distances fit another pose within noise (two jumps near the board
                    // can): never shifted, so flagged rather than passed on.
                    assert!(
                        !row.default.valid(),
                        "{speed_mm_s} mm/s seed {seed} row {n}: a hidden jump passed"
                    );
                    hidden += 1;
                    continue;
                }
                assert!(
                    row.default.valid() && same_pose(&row.default, &row.reference),
                    "{speed_mm_s} mm/s seed {seed} row {n}: jumps {:?}, periods {:?}, {:?} {:?} vs {:?} rms {:?} {:?}",
                    row.row.jumped,
                    row.default.corrected_periods,
                    row.default.problem,
                    row.default.emitter_from_receiver,
                    row.reference.emitter_from_receiver,
                    row.default.rms_mm,
                    row.reference.rms_mm
                );
            }
            println!(
                "{speed_mm_s} mm/s seed {seed}: {} jumped rows, all corrected but {hidden} that fit another pose within noise (flagged); {} of 1200 rows solvable",
                jumped.len(),
                solvable.len()
            );
            assert!(hidden * 50 <= jumped.len(), "{hidden} hidden jumps");
            let uncorrected = jumped
                .iter()
                .filter(|row| !(row.no_unwrap.valid() && same_pose(&row.no_unwrap, &row.reference)))
                .count();
            assert!(
                uncorrected * 2 > jumped.len(),
                "without the correction {uncorrected} of {} jumped rows are lost",
                jumped.len()
            );
        }
    }
}

/// 30 seed-noise samples of a board held still, with one jump at row 20.
fn still_with_a_jump_at_row_20(channels: u16, upward: u16) -> Vec<Segment> {
    vec![Segment {
        motion: Motion::Still,
        volume: Volume::WORKING,
        entry: Entry::Teleport,
        rows: 30,
        start: [0.55, 0.45, 0.5, 0.5, 0.5, 0.3],
        heading: [0.0; 6],
        speed_fraction: 0.0,
        jumps: vec![JumpSpec {
            row: 20,
            channels,
            upward,
        }],
    }]
}

/// [`still_with_a_jump_at_row_20`] with the seed's noise, solved three ways.
fn judged_still_with_a_jump_at_row_20(channels: u16, upward: u16) -> Vec<Judged> {
    let segments = still_with_a_jump_at_row_20(channels, upward);
    solve_all(&layout(), &rows(&layout(), &segments, SEED_NOISE_MM, 3))
}

#[test]
fn on_a_still_board_the_history_tells_a_shift_shared_by_most_channels() {
    // Six channels up a period and one down, on a still board: the history corrects all seven.
    let judged = judged_still_with_a_jump_at_row_20(0b0_0111_1111, 0b0_0011_1111);
    let row = &judged[20];
    assert_eq!(row.default.corrected_periods, row.row.jumped);
    assert!(
        row.default.valid() && same_pose(&row.default, &row.reference),
        "{:?}",
        row.default.problem
    );
    assert!(!row.no_unwrap.valid() || valid_and_wrong(&row.no_unwrap, row));
    // All nine up a period: the sample fits another pose (a period further) within noise, so it is
    // never shifted; the still board's history flags it instead of passing the wrong pose.
    let judged = judged_still_with_a_jump_at_row_20(0x1ff, 0x1ff);
    let row = &judged[20];
    assert!(
        valid_and_wrong(&row.no_unwrap, row),
        "--no-unwrap takes the board a period further"
    );
    assert!(!row.default.valid(), "{:?}", row.default.corrected_periods);
    assert!(
        judged[21..]
            .iter()
            .all(|row| row.default.valid() && same_pose(&row.default, &row.reference))
    );
}

/// How the stream is broken before row 20 of a moving board in `history_break_before_row_20`.
#[derive(Debug, Clone, Copy)]
enum StreamBreak {
    None,
    LostLines,
    CounterRestart,
    TimeGap,
    Reconnect,
}

/// Row 20's fix, with one jumped channel, after `stream_break`.
fn row_20_after(stream_break: StreamBreak) -> TofFix {
    let mut segment = moving_with_sparse_jumps(150.0, 4).remove(0);
    segment.rows = 21;
    segment.jumps = vec![JumpSpec {
        row: 20,
        channels: 1 << 4,
        upward: 0x1ff,
    }];
    let layout = layout();
    let mut rows = rows(&layout, &[segment], 0.0, 0);
    match stream_break {
        StreamBreak::None | StreamBreak::Reconnect => {}
        StreamBreak::LostLines => rows[20].seq += 5,
        StreamBreak::CounterRestart => rows[20].seq = 0,
        StreamBreak::TimeGap => rows[20].t_s += 0.5,
    }
    let mut solver = cobotsense_core::ultrasonic::tof::TofSolver::new(layout, true);
    for row in &rows[..20] {
        assert!(
            solver
                .solve_in_sequence(row.seq, &row.times_us, Some(scenario::TEMP_C), row.t_s)
                .valid()
        );
    }
    if let StreamBreak::Reconnect = stream_break {
        solver.reset();
    }
    solver.solve_in_sequence(
        rows[20].seq,
        &rows[20].times_us,
        Some(scenario::TEMP_C),
        rows[20].t_s,
    )
}

#[test]
fn the_history_ends_at_lost_lines_a_counter_restart_a_time_gap_and_a_reconnect() {
    // Continuous, the history reads the jumped channel and corrects it.
    let continuous = row_20_after(StreamBreak::None);
    assert!(continuous.valid(), "{:?}", continuous.problem);
    assert_eq!(continuous.corrected_periods, [0, 0, 0, 0, 1, 0, 0, 0, 0]);
    // After a break the sample stands alone: the jump leaves it inconsistent, and it stays flagged.
    for stream_break in [
        StreamBreak::LostLines,
        StreamBreak::CounterRestart,
        StreamBreak::TimeGap,
        StreamBreak::Reconnect,
    ] {
        let alone = row_20_after(stream_break);
        assert!(
            !alone.valid() && alone.corrected_periods == [0; PAIRS],
            "{stream_break:?}: {:?} {:?}",
            alone.problem,
            alone.corrected_periods
        );
    }
}

/// Why the sequences keep a shift shared by most channels, and a whole emitter's or receiver's
/// three channels, out of "the data can tell": such a shift, n_ij = a_i + b_j, moves the nine
/// distances to those of another pose. One emitter's three channels a period long, at 400 mm
/// straight ahead, fit a pose far to the side to a few µm.
#[test]
fn an_emitters_three_channels_shifted_fit_another_pose() {
    let segment = Segment {
        motion: Motion::Isolated,
        volume: Volume::WORKING,
        entry: Entry::Teleport,
        rows: 1,
        start: [0.5, 0.5, 0.43, 0.5, 0.5, 0.5],
        heading: [0.0; 6],
        speed_fraction: 0.0,
        jumps: vec![JumpSpec {
            row: 0,
            channels: 0b000_111_000,
            upward: 0x1ff,
        }],
    };
    let judged = solve_all(&layout(), &rows(&layout(), &[segment], 0.0, 0));
    let row = &judged[0];
    let off_mm = position_error_mm(&row.no_unwrap, &row.row.truth).unwrap_or(f64::NAN);
    println!(
        "emitter 2's channels +1 period at {:.0} mm: --no-unwrap valid {}, residual {:.4} mm, {off_mm:.1} mm off",
        row.row.truth.translation.vector.z,
        row.no_unwrap.valid(),
        row.no_unwrap.rms_mm.unwrap_or(f64::NAN)
    );
    assert!(row.no_unwrap.valid() && row.no_unwrap.rms_mm.is_some_and(|rms| rms < 0.05));
    assert!(off_mm > 50.0, "{off_mm}");
    // Nothing in the sample tells: the default gives the same pose, never a different wrong one.
    assert!(same_pose(&row.default, &row.no_unwrap));
}
