//! The experiments panel: pick one of the seeds' experiments, run it (unattended on the simulator,
//! guided on hardware), see its plot and summary, save the CSV and the plot (SVG or PNG).

use cobotsense_core::chart;
use cobotsense_core::protocol::Source;
use leptos::prelude::*;

use crate::bridge_socket::BridgeLink;
use crate::connection::Connection;
use crate::download::{save_svg_as_png, save_text};
use crate::lab::{Kind, Lab, Phase};
use crate::live::Live;

fn save(result: Result<(), wasm_bindgen::JsValue>) {
    if let Err(error) = result {
        leptos::logging::error!("cannot save: {error:?}");
    }
}

#[component]
pub fn ExperimentsPanel(live: Live, link: StoredValue<BridgeLink, LocalStorage>) -> impl IntoView {
    let lab = live.lab;
    let kind = RwSignal::new(Kind::SonarAccuracy);
    let simulated =
        move || matches!(live.connection.get(), Connection::Open(hello) if hello.source == Source::Simulator);
    let step_to_cm = RwSignal::new(100.0f64);
    let run = move |_| {
        let (kind, simulated) = (kind.get_untracked(), simulated());
        lab.set(Lab::start(kind, simulated, step_to_cm.get_untracked() / 100.0));
        let scenario = kind.scenario().filter(|_| simulated);
        if let Some(scenario) = scenario
            && !link.with_value(|link| link.send_scenario(scenario))
        {
            lab.update(|lab| lab.phase = Phase::Failed("not connected to the bridge".into()));
        }
    };
    let phase = move || lab.with(|lab| lab.phase.clone());
    let active = move || lab.with(Lab::is_active);
    let report = move || lab.with(|lab| lab.report.clone());
    let file = move |extension: &str| format!("{}.{extension}", lab.with_untracked(|l| l.kind.name()));
    view! {
        <div class="controls">
            <select on:change=move |e| if let Some(k) = Kind::from_name(&event_target_value(&e)) { kind.set(k) }
                prop:disabled=active>
                {Kind::in_page().map(|k| view! { <option value=k.name()>{k.title()}</option> }).collect::<Vec<_>>()}
            </select>
            <Show when=move || kind.get() == Kind::SonarStep && !simulated()>
                <label>"step to "
                    <input type="number" min="2" max="400" prop:value=move || step_to_cm.get().to_string()
                        on:change=move |e| if let Ok(v) = event_target_value(&e).parse() { step_to_cm.set(v) } />
                    " cm"</label>
            </Show>
            <button class="run" on:click=run prop:disabled=active>"run"</button>
            <span class="mode">{move || if simulated() && kind.get().scenario().is_some() {
                "unattended: the simulator moves the object".to_owned()
            } else {
                kind.get().hardware_instructions().unwrap_or("needs the simulator").to_owned()
            }}</span>
        </div>
        <div class="lab-state" data-phase=move || lab.with(|lab| lab.phase.name())>
            {move || match phase() {
                Phase::Idle => view! { <p>"Pick an experiment and press run."</p> }.into_any(),
                Phase::WaitingForScenario => view! { <p>"waiting for the simulator's scenario to start…"</p> }.into_any(),
                Phase::WaitingForUser { true_m } => {
                    let guided_cm = RwSignal::new((true_m * 100.0).round());
                    view! {
                        <p>
                            "Place the object at "
                            <input type="number" min="2" max="400" prop:value=move || guided_cm.get().to_string()
                                on:change=move |e| if let Ok(v) = event_target_value(&e).parse() { guided_cm.set(v) } />
                            " cm, then "
                            <button on:click=move |_| lab.update(|l| l.take(guided_cm.get_untracked() / 100.0))>"take 10"</button>
                            " or "
                            <button on:click=move |_| lab.update(Lab::finish)>"finish"</button>
                        </p>
                    }.into_any()
                }
                Phase::Running => view! {
                    <p>
                        <progress max="1" value=move || lab.with(|l| l.progress())></progress>
                        " " {move || lab.with(|l| format!("{} samples", l.samples))}
                        <Show when=move || lab.with(|l| l.kind == Kind::SonarStep && !l.simulated)>
                            <button on:click=move |_| {
                                let t_ns = live.sonar.with_untracked(|v| v.latest.as_ref().map(|s| s.t_ns));
                                if let Some(t_ns) = t_ns { lab.update(|l| l.mark_step(t_ns)) }
                            }>"moved"</button>
                        </Show>
                    </p>
                }.into_any(),
                Phase::Done => view! { <p class="summary">{move || report().map(|r| r.summary)}</p> }.into_any(),
                Phase::Failed(why) => view! { <p class="flag bad">{why}</p> }.into_any(),
            }}
        </div>
        {move || report().map(|report| {
            let svg = report.chart.to_svg();
            let csv = report.table.to_csv();
            let (for_svg, for_png) = (svg.clone(), svg.clone());
            view! {
                <div class="chart" inner_html=svg></div>
                <div class="controls">
                    <button on:click=move |_| save(save_text(&file("csv"), "text/csv", &csv))>"save CSV"</button>
                    <button on:click=move |_| save(save_text(&file("svg"), "image/svg+xml", &for_svg))>"save SVG"</button>
                    <button on:click=move |_| save(save_svg_as_png(&file("png"), &for_png,
                        chart::WIDTH as u32, chart::HEIGHT as u32))>"save PNG"</button>
                </div>
            }
        })}
    }
}
