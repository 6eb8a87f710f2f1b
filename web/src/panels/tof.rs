//! TOF board panel: position and angles of the receiver, fit residual, validity, position over time
//! and its spread over the window (seed 003 Fig. 8).

use leptos::prelude::*;

use crate::live::TofView;
use crate::plot::{PLOT_H, PLOT_W, axis, fixed, polyline};

#[component]
pub fn TofPanel(tof: RwSignal<TofView>) -> impl IntoView {
    let latest = move || tof.with(|view| view.latest.clone());
    // Numbers hold the last valid pose; the flag line says when the newest frame was rejected.
    let shown = move || tof.with(|view| view.last_valid.clone());
    let xyz = move |axis: usize| move || fixed(shown().and_then(|s| s.xyz_mm).map(|v| v[axis]), 1);
    let rpy = move |axis: usize| move || fixed(shown().and_then(|s| s.rpy_deg).map(|v| v[axis]), 1);
    let spread = move |axis: usize| move || fixed(tof.with(|v| v.position_mm[axis].std()), 2);
    view! {
        <div class="readout">
            <table class="values">
                <tr><th></th><th>"x"</th><th>"y"</th><th>"z"</th></tr>
                <tr><th>"mm"</th><td data-field="x">{xyz(0)}</td><td data-field="y">{xyz(1)}</td><td data-field="z">{xyz(2)}</td></tr>
                <tr><th>"std 10 s"</th><td>{spread(0)}</td><td>{spread(1)}</td><td>{spread(2)}</td></tr>
                <tr><th></th><th>"roll"</th><th>"pitch"</th><th>"yaw"</th></tr>
                <tr><th>"deg"</th><td>{rpy(0)}</td><td>{rpy(1)}</td><td>{rpy(2)}</td></tr>
            </table>
            <p>
                "residual " {move || fixed(shown().and_then(|s| s.rms_mm), 2)} " mm RMS · "
                {move || format!("{:.0} Hz", tof.with(|v| v.rate.hz()))} " · "
                {move || tof.with(|v| format!("{} jumps corrected, {} invalid", v.jumps_corrected, v.invalid))}
            </p>
            <p class="flag" class:bad=move || latest().is_some_and(|s| !s.valid)>
                {move || match latest() {
                    None => "waiting for samples".to_owned(),
                    Some(s) if s.valid => "valid".to_owned(),
                    Some(s) => format!(
                        "{} (showing the last valid pose)",
                        s.problem.unwrap_or_else(|| "invalid".into())
                    ),
                }}
            </p>
        </div>
        <svg class="timeplot" viewBox=format!("0 0 {PLOT_W} {PLOT_H}") preserveAspectRatio="none"
            role="img" aria-label="z over the last 10 s">
            <polyline class="trace" points=move || tof.with(|v| {
                let (lo, hi) = axis(&v.position_mm[2], 5.0);
                polyline(&v.position_mm[2], lo, hi)
            }) />
        </svg>
    }
}
