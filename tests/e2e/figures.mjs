// Figures from measured times, shared by the end-to-end tests and the browser benches: medians, p95, and
// the person detector's answers read off successive `window.cobotsense.state()` snapshots.

/** The median of `values` (the mean of the two middle ones for an even count); NaN when there are none. */
export function median(values) {
  const sorted = [...values].sort((a, b) => a - b);
  return sorted.length ? (sorted[(sorted.length - 1) >> 1] + sorted[sorted.length >> 1]) / 2 : NaN;
}

/** A benchmark's `ms`: the median (the upper one of an even count) and the 95th percentile. */
export function medianAndP95(ms) {
  const sorted = [...ms].sort((a, b) => a - b);
  return { median: sorted[Math.floor(sorted.length / 2)], p95: sorted[Math.ceil(sorted.length * 0.95) - 1] };
}

/**
 * The person detector's answers seen in state snapshots: a `detect_latency_ms` other than the last one seen
 * is a new answer, kept with its `detect_delay_ms`. `last`: the value to take as already seen (null: none).
 */
export class PersonAnswers {
  constructor(last = null) {
    this.latencies = [];
    this.delays = [];
    this.last = last;
  }

  /** Takes one snapshot of the state. */
  see(state) {
    if (state.detect_latency_ms === null || state.detect_latency_ms === this.last) return;
    this.latencies.push(state.detect_latency_ms);
    if (state.detect_delay_ms !== null) this.delays.push(state.detect_delay_ms);
    this.last = state.detect_latency_ms;
  }
}
