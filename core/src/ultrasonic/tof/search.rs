//! The search among a few sets of whole-period shifts of one sample: each set is solved, and the one
//! that fits best is taken only when it fits clearly better than every other set that gives a valid
//! pose ([`CLEAR_MARGIN_SIGMA2`]). On a 48 mm board a jump on one channel can often be explained
//! almost as well by a jump on another; then no set is taken.

use super::fit_quality::{CLEAR_MARGIN_SIGMA2, sum_of_squares_mm2};
use super::{Layout, PAIRS, TofFix, solve_distances};

/// `base` with each of `channels` moved by -1, 0 or +1 more period, every combination (3^n sets, `base`
/// among them; at most `max_periods` off any channel).
pub(crate) fn with_channels_moved(
    base: [i32; PAIRS],
    channels: &[usize],
    max_periods: i32,
) -> Vec<[i32; PAIRS]> {
    channels.iter().fold(vec![base], |sets, &k| {
        sets.iter()
            .flat_map(|set| {
                [-1, 0, 1].into_iter().filter_map(move |step| {
                    let mut moved = *set;
                    moved[k] += step;
                    (moved[k].abs() <= max_periods).then_some(moved)
                })
            })
            .collect()
    })
}

/// The set of `sets` (periods to take off each channel of `distances_mm`, λ = `wavelength_mm`)
/// whose solve fits clearly best, with that solve; `None` when no set gives a valid pose or two fit
/// about equally well.
pub(crate) fn clearly_best_shift(
    layout: &Layout,
    distances_mm: &[f64; PAIRS],
    wavelength_mm: f64,
    sets: &[[i32; PAIRS]],
) -> Option<(TofFix, [i32; PAIRS])> {
    let mut solved: Vec<(TofFix, [i32; PAIRS])> = sets
        .iter()
        .map(|set| {
            let shifted: [f64; PAIRS] =
                std::array::from_fn(|k| distances_mm[k] - f64::from(set[k]) * wavelength_mm);
            (solve_distances(layout, &shifted), *set)
        })
        .filter(|(fix, _)| fix.valid())
        .collect();
    solved.sort_by(|a, b| sum_of_squares_mm2(&a.0).total_cmp(&sum_of_squares_mm2(&b.0)));
    let margin_mm2 = CLEAR_MARGIN_SIGMA2 * layout.distance_sigma_mm.powi(2);
    let mut ranked = solved.into_iter();
    let best = ranked.next()?;
    match ranked.next() {
        Some(rival) if sum_of_squares_mm2(&rival.0) - sum_of_squares_mm2(&best.0) < margin_mm2 => None,
        _ => Some(best),
    }
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;

    #[test]
    fn every_combination_of_the_channels_is_a_set() {
        let mut base = [0; PAIRS];
        base[1] = 1;
        let sets = with_channels_moved(base, &[1, 4], 1);
        // Channel 1 already one up: -1 or 0 more; channel 4: -1, 0, +1.
        assert_eq!(sets.len(), 6);
        assert!(sets.contains(&base));
        assert!(
            sets.iter()
                .all(|set| set[1] >= 0 && set[1] <= 1 && set[4].abs() <= 1)
        );
        assert_eq!(with_channels_moved([0; PAIRS], &[], 1), vec![[0; PAIRS]]);
    }
}
