//! The safety view: the zone, large and coloured, with the reasoning (which input, which margin), a
//! top-down picture of the zones around the robot base, the ISO/TS 15066 terms, the zone model's
//! settings and the log of zone changes. Says plainly that it is not a certified safety function.

use cobotsense_core::safety::{SafetyConfig, Zone, ZoneModel};
use leptos::prelude::*;

use crate::plot::fixed;
use crate::safety_feed::SafetyState;

/// Log entries shown, newest first.
const LOG_SHOWN: usize = 8;

fn headline(zone: Zone) -> &'static str {
    match zone {
        Zone::Safe => "SAFE",
        Zone::Warning => "WARNING",
        Zone::ProtectiveStop => "PROTECTIVE STOP",
    }
}

/// A numeric setting of the zone model.
#[component]
fn Setting(
    safety: RwSignal<SafetyState>,
    label: &'static str,
    unit: &'static str,
    get: fn(&SafetyConfig) -> f64,
    set: fn(&mut SafetyConfig, f64),
) -> impl IntoView {
    let value = move || safety.with(|s| get(&s.monitor.config).to_string());
    view! {
        <label class="setting">
            {label} " "
            <input type="number" step="0.01" min="0" prop:value=value on:change=move |e| {
                if let Ok(v) = event_target_value(&e).parse::<f64>() && v.is_finite() && v >= 0.0 {
                    safety.update(|s| set(&mut s.monitor.config, v));
                }
            } />
            " " {unit}
        </label>
    }
}

/// Top-down view: robot base at the bottom centre, protective and warning distances as rings, the person
/// at the decided distance.
#[component]
fn ZonePicture(safety: RwSignal<SafetyState>) -> impl IntoView {
    let geometry = move || {
        safety.with(|s| {
            let d = s.decision.as_ref();
            let (protective, warning, distance) = (
                d.and_then(|d| d.protective_m),
                d.and_then(|d| d.warning_m),
                d.and_then(|d| d.distance_m),
            );
            let reach = [protective, warning, distance]
                .into_iter()
                .flatten()
                .fold(1.0f64, f64::max)
                * 1.15;
            let scale = 190.0 / reach;
            (
                protective.map(|r| r * scale),
                warning.map(|r| r * scale),
                distance.map(|r| r * scale),
                reach,
            )
        })
    };
    view! {
        <svg class="zones" viewBox="0 0 400 210" role="img" aria-label="zones around the robot, top down">
            {move || {
                let (protective, warning, distance, reach) = geometry();
                let ring = |r: Option<f64>, class: &'static str| r.map(|r| view! {
                    <path class=class d=format!("M {} 200 A {r} {r} 0 0 1 {} 200 Z", 200.0 - r, 200.0 + r) />
                });
                view! {
                    {ring(warning, "ring warning")}
                    {ring(protective, "ring protective")}
                    <rect class="robot" x="190" y="190" width="20" height="12" />
                    {distance.map(|d| view! { <circle class="person" cx="200" cy=200.0 - d r="6" /> })}
                    <text x="4" y="14" class="scale">{format!("radius shown: {reach:.2} m")}</text>
                }
            }}
        </svg>
    }
}

#[component]
pub fn SafetyPanel(safety: RwSignal<SafetyState>) -> impl IntoView {
    let decision = move || safety.with(|s| s.decision.clone());
    let zone = move || decision().map_or(Zone::ProtectiveStop, |d| d.zone);
    let is_ssm = move || safety.with(|s| s.monitor.config.model == ZoneModel::Ssm);
    let set_model = move |e: leptos::ev::Event| {
        let model = if event_target_value(&e) == "fixed" {
            ZoneModel::Fixed {
                protective_m: 0.5,
                warning_m: 1.0,
            }
        } else {
            ZoneModel::Ssm
        };
        safety.update(|s| s.monitor.config.model = model);
    };
    let separation = move || decision().and_then(|d| d.separation);
    let term = move |pick: fn(&cobotsense_core::safety::Separation) -> f64| {
        move || fixed(separation().map(|s| pick(&s)), 3)
    };
    view! {
        <div class="zone" data-zone=move || zone().name()>
            <div class="zone-name">{move || headline(zone())}</div>
            <div class="zone-distance">
                {move || decision().and_then(|d| Some(format!("{:.2} m by the {}", d.distance_m?, d.input?.name())))
                    .unwrap_or_else(|| "no distance".into())}
            </div>
        </div>
        <p class="reason" data-field="reason">{move || decision().map(|d| d.reason).unwrap_or_default()}</p>
        <div class="plots">
            <ZonePicture safety=safety />
            <table class="values terms">
                <tr><th colspan="2">"ISO/TS 15066 S_p"</th></tr>
                <tr><td>"S_h person"</td><td>{term(|s| s.person_m)} " m"</td></tr>
                <tr><td>"S_r robot reaction"</td><td>{term(|s| s.robot_reaction_m)} " m"</td></tr>
                <tr><td>"S_s robot stopping"</td><td>{term(|s| s.robot_stopping_m)} " m"</td></tr>
                <tr><td>"C intrusion"</td><td>{term(|s| s.intrusion_m)} " m"</td></tr>
                <tr><td>"Z_d sensor"</td><td>{term(|s| s.sensor_uncertainty_m)} " m"</td></tr>
                <tr><td>"Z_r robot"</td><td>{term(|s| s.robot_uncertainty_m)} " m"</td></tr>
                <tr><th>"S_p"</th><th>{term(|s| s.total_m)} " m"</th></tr>
                <tr><td>"v_h used"</td><td>{move || fixed(separation().map(|s| s.person_speed_m_s), 2)} " m/s"</td></tr>
            </table>
        </div>
        <details class="settings">
            <summary>"zone model"</summary>
            <label class="setting">"model "
                <select on:change=set_model>
                    <option value="ssm" selected>"ISO/TS 15066 speed and separation"</option>
                    <option value="fixed">"fixed distances"</option>
                </select>
            </label>
            <Show when=is_ssm fallback=move || view! {
                <Setting safety=safety label="protective" unit="m"
                    get=|c| match c.model { ZoneModel::Fixed { protective_m, .. } => protective_m, ZoneModel::Ssm => 0.0 }
                    set=|c, v| if let ZoneModel::Fixed { protective_m, .. } = &mut c.model { *protective_m = v } />
                <Setting safety=safety label="warning" unit="m"
                    get=|c| match c.model { ZoneModel::Fixed { warning_m, .. } => warning_m, ZoneModel::Ssm => 0.0 }
                    set=|c, v| if let ZoneModel::Fixed { warning_m, .. } = &mut c.model { *warning_m = v } />
            }>
                <Setting safety=safety label="robot speed v_r" unit="m/s" get=|c| c.robot_speed_m_s set=|c, v| c.robot_speed_m_s = v />
                <Setting safety=safety label="reaction time T_r" unit="s" get=|c| c.reaction_time_s set=|c, v| c.reaction_time_s = v />
                <Setting safety=safety label="stopping time T_s" unit="s" get=|c| c.stopping_time_s set=|c, v| c.stopping_time_s = v />
                <Setting safety=safety label="intrusion C" unit="m" get=|c| c.intrusion_m set=|c, v| c.intrusion_m = v />
                <Setting safety=safety label="assumed person speed" unit="m/s" get=|c| c.person_speed_assumed_m_s set=|c, v| c.person_speed_assumed_m_s = v />
                <Setting safety=safety label="person speed at least" unit="m/s" get=|c| c.person_speed_floor_m_s set=|c, v| c.person_speed_floor_m_s = v />
                <Setting safety=safety label="warning margin" unit="m" get=|c| c.warning_margin_m set=|c, v| c.warning_margin_m = v />
            </Show>
            <Setting safety=safety label="hysteresis" unit="m" get=|c| c.hysteresis_m set=|c, v| c.hysteresis_m = v />
            <Setting safety=safety label="inputs stale after" unit="s" get=|c| c.stale_after_s set=|c, v| c.stale_after_s = v />
        </details>
        <ol class="zone-log" reversed>
            {move || safety.with(|s| {
                s.monitor.log().rev().take(LOG_SHOWN).map(|change| view! {
                    <li data-zone=change.to.name()>
                        {format!("{:.1} s: {} → {}: {}", change.t_s, change.from.name(), change.to.name(), change.reason)}
                    </li>
                }).collect::<Vec<_>>()
            })}
        </ol>
        <p class="note">"Not a certified safety function: the sonar and webcam are not safety-rated sensors and \
            this view is not validated to ISO 13849 or IEC 62061. Use it to explore and tune a layout; the \
            robot's protective stop must come from a certified system. Assumptions: the sonar pair sits at \
            the robot base; a person is 1.7 m tall and the webcam sees 60° across; no reading for a second \
            means stop."</p>
    }
}
