//! The zone decision: each fresh input's distance against its protective and warning distances, the
//! strictest zone wins, with hysteresis on the way out and a fail-safe stop when no input is fresh.
//! Zone changes are logged with their reasons.

use std::collections::VecDeque;

use serde::Serialize;

use super::{ApproachSpeed, SafetyConfig, Separation, ZoneModel, protective_separation};

crate::named_enum! {
    /// The cell's state, strictest last.
    #[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize)]
    pub enum Zone("zone") {
        Safe = "safe",
        Warning = "warning",
        ProtectiveStop = "protective_stop",
    }
}

crate::named_enum! {
    /// Which input a distance comes from.
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
    pub enum InputKind("input") {
        Sonar = "sonar",
        Camera = "camera",
    }
}

/// One input's reading of the person–robot distance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RangeInput {
    pub kind: InputKind,
    pub distance_m: f64,
    /// Position uncertainty of this reading (the sonar's ΔD, the camera's relative error), m.
    pub uncertainty_m: f64,
    /// When the reading was taken, s (the caller's clock, the same as `update`'s `now_s`).
    pub at_s: f64,
    /// The sonar heard no echo: nothing in its beam up to `distance_m` (its range).
    pub clear: bool,
}

/// What the view shows: the zone, the distance and input that decided it, and why.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Decision {
    pub zone: Zone,
    pub distance_m: Option<f64>,
    pub input: Option<InputKind>,
    pub protective_m: Option<f64>,
    pub warning_m: Option<f64>,
    /// Distance minus the protective distance, m.
    pub margin_m: Option<f64>,
    /// The SSM terms, when that model decided.
    pub separation: Option<Separation>,
    pub reason: String,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ZoneChange {
    pub t_s: f64,
    pub from: Zone,
    pub to: Zone,
    pub reason: String,
}

/// Log entries kept.
const LOG_LEN: usize = 100;

#[derive(Debug, Clone)]
pub struct ZoneMonitor {
    pub config: SafetyConfig,
    sonar_speed: ApproachSpeed,
    camera_speed: ApproachSpeed,
    zone: Option<Zone>,
    log: VecDeque<ZoneChange>,
}

/// One input's verdict before the inputs are compared.
struct Verdict {
    zone: Zone,
    input: RangeInput,
    protective_m: f64,
    warning_m: f64,
    separation: Option<Separation>,
}

impl ZoneMonitor {
    pub fn new(config: SafetyConfig) -> Self {
        Self {
            config,
            sonar_speed: ApproachSpeed::default(),
            camera_speed: ApproachSpeed::default(),
            zone: None,
            log: VecDeque::new(),
        }
    }

    /// Zone changes, oldest first.
    pub fn log(&self) -> impl DoubleEndedIterator<Item = &ZoneChange> + ExactSizeIterator {
        self.log.iter()
    }

    /// Decides the zone at `now_s` from the latest reading of each input (`None`: no reading).
    pub fn update(&mut self, now_s: f64, inputs: &[RangeInput]) -> Decision {
        let stale_after_s = self.config.stale_after_s;
        let fresh: Vec<RangeInput> = inputs
            .iter()
            .copied()
            .filter(|i| i.distance_m.is_finite() && now_s - i.at_s <= stale_after_s)
            .collect();
        for kind in [InputKind::Sonar, InputKind::Camera] {
            let speed = self.speed_mut(kind);
            match fresh.iter().find(|i| i.kind == kind && !i.clear) {
                Some(input) => speed.push(input.at_s, input.distance_m),
                None => speed.clear(),
            }
        }
        let current = self.zone.unwrap_or(Zone::Safe);
        let verdict = fresh
            .iter()
            .map(|input| self.verdict(input, current))
            .max_by(|a, b| {
                a.zone.cmp(&b.zone).then(
                    // Same zone: the smaller margin decides.
                    (b.input.distance_m - b.protective_m).total_cmp(&(a.input.distance_m - a.protective_m)),
                )
            });
        let decision = match verdict {
            Some(verdict) => self.explain(&verdict, fresh.len()),
            None => Decision {
                zone: Zone::ProtectiveStop,
                distance_m: None,
                input: None,
                protective_m: None,
                warning_m: None,
                margin_m: None,
                separation: None,
                reason: format!(
                    "no sensor reading in the last {stale_after_s:.1} s: fail-safe protective stop"
                ),
            },
        };
        if self.zone != Some(decision.zone) {
            if let Some(from) = self.zone {
                if self.log.len() == LOG_LEN {
                    self.log.pop_front();
                }
                self.log.push_back(ZoneChange {
                    t_s: now_s,
                    from,
                    to: decision.zone,
                    reason: decision.reason.clone(),
                });
            }
            self.zone = Some(decision.zone);
        }
        decision
    }

    fn speed_mut(&mut self, kind: InputKind) -> &mut ApproachSpeed {
        match kind {
            InputKind::Sonar => &mut self.sonar_speed,
            InputKind::Camera => &mut self.camera_speed,
        }
    }

    fn verdict(&self, input: &RangeInput, current: Zone) -> Verdict {
        let config = &self.config;
        let (protective_m, warning_m, separation) = match config.model {
            ZoneModel::Fixed {
                protective_m,
                warning_m,
            } => (
                protective_m + input.uncertainty_m,
                warning_m + input.uncertainty_m,
                None,
            ),
            ZoneModel::Ssm => {
                let speed = match input.kind {
                    InputKind::Sonar => self.sonar_speed.m_s(),
                    InputKind::Camera => self.camera_speed.m_s(),
                };
                let separation = protective_separation(config, speed, input.uncertainty_m);
                (
                    separation.total_m,
                    separation.total_m + config.warning_margin_m.max(0.0),
                    Some(separation),
                )
            }
        };
        // Leaving a zone for a less strict one needs the hysteresis on top of the boundary.
        let pad = |zone: Zone| {
            if current >= zone {
                config.hysteresis_m.max(0.0)
            } else {
                0.0
            }
        };
        let d = input.distance_m;
        let zone = if d <= protective_m + pad(Zone::ProtectiveStop) {
            Zone::ProtectiveStop
        } else if d <= warning_m + pad(Zone::Warning) {
            Zone::Warning
        } else {
            Zone::Safe
        };
        Verdict {
            zone,
            input: *input,
            protective_m,
            warning_m,
            separation,
        }
    }

    fn explain(&self, verdict: &Verdict, inputs: usize) -> Decision {
        let Verdict {
            zone,
            input,
            protective_m,
            warning_m,
            separation,
        } = verdict;
        let reading = if input.clear {
            format!(
                "{}: no echo, nothing within {:.2} m",
                input.kind.name(),
                input.distance_m
            )
        } else {
            format!(
                "{} distance {:.3} ± {:.3} m",
                input.kind.name(),
                input.distance_m,
                input.uncertainty_m
            )
        };
        let speed = separation.map_or(String::new(), |s| {
            format!(", person speed {:.2} m/s", s.person_speed_m_s)
        });
        let margin = input.distance_m - protective_m;
        let place = match zone {
            Zone::ProtectiveStop => format!("within the protective distance {protective_m:.3} m"),
            Zone::Warning => format!(
                "inside the warning distance {warning_m:.3} m, {margin:.3} m beyond the protective {protective_m:.3} m"
            ),
            Zone::Safe => format!("beyond the warning distance {warning_m:.3} m"),
        };
        let others = if inputs > 1 {
            " (the stricter of the inputs)"
        } else {
            ""
        };
        Decision {
            zone: *zone,
            distance_m: Some(input.distance_m),
            input: Some(input.kind),
            protective_m: Some(*protective_m),
            warning_m: Some(*warning_m),
            margin_m: Some(margin),
            separation: *separation,
            reason: format!("{reading}{others} is {place}{speed}"),
        }
    }
}
