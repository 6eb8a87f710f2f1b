//! Tiny SVG plotting for the live panels: scale a history into a polyline, format numbers.

use crate::live::{HISTORY_S, History};

/// Plot area in SVG units.
pub const PLOT_W: f64 = 400.0;
pub const PLOT_H: f64 = 120.0;

/// The `points` attribute of a polyline for `history` over the last `HISTORY_S` seconds, with the
/// value axis from `lo` to `hi`.
pub fn polyline(history: &History, lo: f64, hi: f64) -> String {
    let Some(now) = history.last_t() else {
        return String::new();
    };
    let span = if hi > lo { hi - lo } else { 1.0 };
    history
        .points()
        .map(|(t, v)| {
            let x = PLOT_W * (1.0 - (now - t) / HISTORY_S);
            let y = PLOT_H * (1.0 - (v - lo) / span);
            format!("{x:.1},{y:.1}")
        })
        .collect::<Vec<_>>()
        .join(" ")
}

/// Value axis for a history: its range with a margin, at least `min_span` wide.
pub fn axis(history: &History, min_span: f64) -> (f64, f64) {
    let (lo, hi) = history.range().unwrap_or((0.0, min_span));
    let middle = (lo + hi) / 2.0;
    let half = ((hi - lo) * 0.6).max(min_span / 2.0);
    (middle - half, middle + half)
}

/// A number with `digits` decimals, or an em dash when absent.
pub fn fixed(value: Option<f64>, digits: usize) -> String {
    value.map_or_else(|| "—".to_owned(), |v| format!("{v:.digits$}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn polyline_spans_the_plot() {
        let mut history = History::default();
        history.push(0.0, 0.0);
        history.push(10.0, 1.0);
        assert_eq!(polyline(&history, 0.0, 1.0), "0.0,120.0 400.0,0.0");
        assert_eq!(fixed(None, 2), "—");
        assert_eq!(fixed(Some(0.51234), 3), "0.512");
        let (lo, hi) = axis(&history, 0.1);
        assert!(lo < 0.0 && hi > 1.0);
    }
}
