//! HC-SR04 pair panel: d1, d2, D ± ΔD, a top-down view of the pair as the bridge's `hello` describes it
//! (sensors on the baseline, beams around the tilted axes: `SonarGeometry::beam_outline_m`) with the
//! object, and distance over time (seed 000 Fig. 4).

use leptos::prelude::*;

use cobotsense_core::ultrasonic::sonar::SonarGeometry;

use crate::live::SonarView;
use crate::plot::{PLOT_H, PLOT_W, axis, fixed, polyline};

/// Top-down view: metres to SVG units (2 m deep, ±1 m wide).
const VIEW_SCALE: f64 = 100.0;
/// How far the drawn beams reach along their axes, m.
const BEAM_REACH_M: f64 = 2.0;

/// The pair's frame (x along the baseline, y forward, m) to the view's SVG units.
fn to_view((x_m, y_m): (f64, f64)) -> (f64, f64) {
    (100.0 + x_m * VIEW_SCALE, 200.0 - y_m * VIEW_SCALE)
}

/// Sensor `sensor`'s beam as an SVG polygon.
fn beam_points(geometry: &SonarGeometry, sensor: u8) -> String {
    geometry
        .beam_outline_m(sensor, BEAM_REACH_M)
        .map(|point| {
            let (x, y) = to_view(point);
            format!("{x:.2},{y:.2}")
        })
        .join(" ")
}

#[component]
pub fn SonarPanel(sonar: RwSignal<SonarView>, geometry: RwSignal<SonarGeometry>) -> impl IntoView {
    let latest = move || sonar.with(|view| view.latest.clone());
    // Readouts hold the last sample with a position: a single missed echo (common with HC-SR04s) must not
    // blank the numbers; the flag line below says when the newest sample had no echo.
    let shown = move || sonar.with(|view| view.last_valid.clone());
    let value = move |pick: fn(&cobotsense_core::protocol::Hcsr04Sample) -> Option<f64>, digits| {
        move || fixed(shown().as_ref().and_then(pick), digits)
    };
    let object = move || shown().and_then(|s| Some(to_view((s.x_m?, s.y_m?))));
    let beam = move |sensor: u8| move || geometry.with(|g| beam_points(g, sensor));
    let sensor_x = move |sensor: u8| move || geometry.with(|g| to_view((g.sensor_x_m(sensor), 0.0)).0);
    view! {
        <div class="readout">
            <div class="big" data-field="D">
                {value(|s| s.distance_m, 3)} " m "
                <span class="pm">"± " {value(|s| s.distance_err_m.map(|e| e * 1000.0), 1)} " mm"</span>
            </div>
            <table class="values">
                <tr><th>"d1"</th><td>{value(|s| s.d1_m, 3)} " m"</td><th>"d2"</th><td>{value(|s| s.d2_m, 3)} " m"</td></tr>
                <tr><th>"x"</th><td>{value(|s| s.x_m, 3)} " m"</td><th>"y"</th><td>{value(|s| s.y_m, 3)} " m"</td></tr>
                <tr>
                    <th>"rate"</th><td>{move || format!("{:.1} Hz", sonar.with(|v| v.rate.hz()))}</td>
                    <th>"no echo"</th><td>{move || sonar.with(|v| format!("{} of {}", v.no_echo, v.samples))}</td>
                </tr>
            </table>
            <p class="flag" class:bad=move || latest().is_some_and(|s| !s.valid)>
                {move || match latest() {
                    None => "waiting for samples".to_owned(),
                    Some(s) if s.valid && s.in_beam => "valid".to_owned(),
                    Some(s) if s.valid => "valid, but outside a beam".to_owned(),
                    Some(s) => format!(
                        "{} (showing the last valid reading)",
                        s.problem.unwrap_or_else(|| "invalid".into())
                    ),
                }}
            </p>
        </div>
        <div class="plots">
            <svg class="topdown" viewBox="0 0 200 210" role="img" aria-label="top-down view of the sonar pair">
                <polygon class="beam" points=beam(1) />
                <polygon class="beam" points=beam(2) />
                <circle class="sensor" cx=sensor_x(1) cy="200" r="3" />
                <circle class="sensor" cx=sensor_x(2) cy="200" r="3" />
                {move || object().map(|(x, y)| view! { <circle class="object" cx=x cy=y r="4" /> })}
            </svg>
            <svg class="timeplot" viewBox=format!("0 0 {PLOT_W} {PLOT_H}") preserveAspectRatio="none"
                role="img" aria-label="distance over the last 10 s">
                <polyline class="trace" points=move || sonar.with(|v| {
                    let (lo, hi) = axis(&v.distance_m, 0.05);
                    polyline(&v.distance_m, lo, hi)
                }) />
            </svg>
        </div>
    }
}
