//! Timing for the custom-harness benches: per-call milliseconds, median and 95th percentile.

use std::time::Instant;

/// Runs `run` `warmup` times untimed, then `runs` times timed: (median ms, p95 ms).
pub fn median_p95_ms(runs: usize, warmup: usize, mut run: impl FnMut()) -> (f64, f64) {
    for _ in 0..warmup {
        run();
    }
    let mut ms: Vec<f64> = (0..runs.max(1))
        .map(|_| {
            let started = Instant::now();
            run();
            started.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    ms.sort_by(f64::total_cmp);
    let at = |q: f64| ms[((ms.len() - 1) as f64 * q).round() as usize];
    (at(0.5), at(0.95))
}
