//! Motion scenarios for the simulator (docs/cli.md): where the sonar's object and the TOF receiver
//! are at a given time or sample.

use serde::{Deserialize, Serialize};

/// Where `static` (and the TOF-only scenarios) hold the sonar's object: this far straight ahead, m.
pub const SONAR_STATIC_M: f64 = 0.5;
/// `step` (seed 000 exp. 2): the sonar's object starts here, m ...
pub const SONAR_STEP_FROM_M: f64 = SONAR_STATIC_M;
/// ... and is moved here, m ...
pub const SONAR_STEP_TO_M: f64 = 1.0;
/// ... starting this long after the scenario starts, s (the move then takes `step_ramp_s`).
pub const STEP_AT_S: f64 = 5.0;
/// Where `static` holds the TOF receiver: this far along the axis, facing, mm.
pub const TOF_STATIC_Z_MM: f64 = 400.0;
/// `step` moves the TOF receiver from [`TOF_STATIC_Z_MM`] to here, mm.
pub const TOF_STEP_TO_Z_MM: f64 = 450.0;

crate::named_enum! {
    /// How the simulated object and receiver move (`--scenario`, the page's `control` message).
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
    #[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
    pub enum Scenario("scenario") {
        /// Held still (sonar 0.5 m ahead; TOF receiver 400 mm ahead, facing).
        Static = "static",
        /// 0.5 m, then moved by hand to 1.0 m from 5 s on, in `step_ramp_s` (seed 000 exp. 2); TOF
        /// 400 -> 450 mm.
        Step = "step",
        /// 0.10 m to 1.00 m in 0.10 m steps, `dwell` samples each, then again (seed 000 exp. 1).
        Sweep = "sweep",
        /// Back and forth: sonar 0.3..1.0 m at 0.2 m/s; TOF ±100 mm along z at `speed_mm_s`.
        Triangle = "triangle",
        /// A bounded random walk.
        RandomWalk = "random-walk",
        /// TOF only (the pair's object as in `static`): the receiver turned to put three pairs on the
        /// axis, moved along it through seed 003 Fig. 4's distances (`tof_sweeps`), then again.
        AxialSweep = "axial-sweep",
        /// TOF only: at each of seed 003 Fig. 5's distances, the receiver moved sideways without
        /// re-orientation, 0° to 80° off the axis (`tof_sweeps`), then again.
        LateralSweep = "lateral-sweep",
        /// TOF only: the receiver held still, facing, at seed 003 Fig. 8's pose (140, 80, 410) mm.
        OffsetStatic = "offset-static",
    }
}

/// A triangle wave between `low` and `high` moving at `speed` (units per second).
pub(crate) fn triangle(t_s: f64, low: f64, high: f64, speed: f64) -> f64 {
    let span = high - low;
    if span <= 0.0 || speed <= 0.0 {
        return low;
    }
    let phase = (t_s * speed / span).rem_euclid(2.0);
    low + span * if phase < 1.0 { phase } else { 2.0 - phase }
}

/// The sweep's level for sample `n`: 0.10, 0.20, ... 1.00 (scaled by the caller), `dwell` samples each.
pub(crate) fn sweep_step(n: u64, dwell: u32) -> f64 {
    let step = (n / u64::from(dwell.max(1))) % 10;
    (step + 1) as f64 / 10.0
}

/// The step scenario's level at `t_s`: `before` until `at_s`, then moved at a steady speed to reach
/// `after` `ramp_s` later (at once when `ramp_s` is 0).
pub(crate) fn step_level(t_s: f64, before: f64, after: f64, at_s: f64, ramp_s: f64) -> f64 {
    if t_s < at_s {
        return before;
    }
    let done = if ramp_s > 0.0 {
        ((t_s - at_s) / ramp_s).min(1.0)
    } else {
        1.0
    };
    before + (after - before) * done
}
