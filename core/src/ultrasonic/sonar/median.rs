//! Median of N pings ignoring no-echo readings, as NewPing's `ping_median`.

/// The median of the readings that are echoes (> 0 and finite); `None` when none is.
///
/// Like NewPing, an even count takes the upper of the two middle values (`sorted[n / 2]`), so the
/// result is always one of the readings.
pub fn ping_median(readings: &[f64]) -> Option<f64> {
    let mut echoes: Vec<f64> = readings
        .iter()
        .copied()
        .filter(|r| r.is_finite() && *r > 0.0)
        .collect();
    if echoes.is_empty() {
        return None;
    }
    echoes.sort_by(f64::total_cmp);
    echoes.get(echoes.len() / 2).copied()
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::ping_median;

    #[test]
    fn ignores_no_echo_and_takes_upper_middle() {
        assert_eq!(ping_median(&[0.0, 0.0]), None);
        assert_eq!(ping_median(&[]), None);
        assert_eq!(ping_median(&[1200.0, 0.0, 1180.0, 5000.0, 1190.0]), Some(1200.0));
        assert_eq!(ping_median(&[3.0, 1.0, f64::NAN, 2.0]), Some(2.0));
        assert_eq!(ping_median(&[4.0, 1.0]), Some(4.0));
    }
}
