//! The page: header with the bridge connection (and the simulator's scenario), and the main panels.

use cobotsense_core::protocol::Source;
use cobotsense_core::sim::Scenario;
use leptos::prelude::*;

use crate::bridge_socket::BridgeLink;
use crate::live::Live;
use std::cell::RefCell;
use std::rc::Rc;

use crate::camera::{CameraPanel, Vision};
use crate::cloud_view::feed::CloudFeed;
use crate::cloud_view::{CloudPanel, CloudStats};
use crate::connection::Connection;
use crate::panels::experiments::ExperimentsPanel;
use crate::panels::safety::SafetyPanel;
use crate::panels::sonar::SonarPanel;
use crate::panels::tof::TofPanel;
use crate::safety_feed::SafetyState;
use crate::test_hook;
use crate::video_source::VideoSource;

#[component]
pub fn App() -> impl IntoView {
    let live = Live::new();
    let video = RwSignal::new(VideoSource::Starting);
    let vision = Vision::new();
    // Local storage: the feed is shared by the camera loop and the 3D view on the page's thread.
    let cloud_feed = StoredValue::new_local(Rc::new(RefCell::new(CloudFeed::default())));
    let cloud_stats = RwSignal::new(CloudStats::default());
    // Local storage: the link holds browser objects, which never leave the page's thread.
    let link = StoredValue::new_local(BridgeLink::connect(live));
    let safety = RwSignal::new(SafetyState::default());
    feed_safety(live, vision, safety);
    crate::experiment_feed::feed_experiments(live.lab, vision);
    if let Err(error) = test_hook::install(live, video, vision, cloud_stats, safety) {
        leptos::logging::error!("cannot install window.cobotsense: {error:?}");
    }
    let simulated =
        move || matches!(live.connection.get(), Connection::Open(hello) if hello.source == Source::Simulator);
    view! {
        <header class="topbar">
            <h1>"cobotsense"</h1>
            <ConnectionBadge connection=live.connection />
            <Show when=move || live.cells.with(|c| !c.cells.is_empty())>
                <CellPicker live=live link=link />
            </Show>
            <Show when=simulated>
                <ScenarioPicker link=link />
            </Show>
            <BridgeAddress link=link />
            <span class="status">{move || live.status.with(|s| s.as_ref().map(|s| s.message.clone()))}</span>
        </header>
        <main class="panels">
            <Panel id="camera" title="Camera and tracking">
                <CameraPanel source=video vision=vision cloud=cloud_feed />
            </Panel>
            <Panel id="sonar" title="HC-SR04 sonar pair">
                <SonarPanel sonar=live.sonar geometry=live.sonar_geometry />
            </Panel>
            <Panel id="safety" title="Safety view (camera + sonar)">
                <SafetyPanel safety=safety />
            </Panel>
            <Panel id="tof" title="TOF board pose">
                <TofPanel tof=live.tof />
            </Panel>
            <Panel id="cloud" title="Point cloud">
                <CloudPanel feed=cloud_feed stats=cloud_stats tof=live.tof lab=live.lab />
            </Panel>
            <Panel id="experiments" title="Experiments (seeds 000, 002, 003, 004)">
                <ExperimentsPanel live=live link=link />
            </Panel>
        </main>
    }
}

/// Keeps the safety view's decision current: on each sonar sample and camera frame, and every 250 ms so a
/// silent input goes stale (and the view fails safe) even when nothing arrives.
fn feed_safety(live: Live, vision: Vision, safety: RwSignal<SafetyState>) {
    let now_s = || crate::clock::now_ms() / 1e3;
    Effect::new(move |_| {
        if let Some(sample) = live.sonar.with(|v| v.latest.clone()) {
            safety.update(|s| {
                s.on_sonar(&sample, now_s());
                s.decide(now_s());
            });
        }
    });
    Effect::new(move |_| {
        let people = vision.people.get();
        safety.update(|s| s.camera.on_people(&people, now_s()));
    });
    Effect::new(move |_| {
        let track = vision.track.get();
        let (width, _) = vision.size.get_untracked();
        safety.update(|s| {
            s.on_frame(track.as_ref(), width, now_s());
            s.decide(now_s());
        });
    });
    let tick = wasm_bindgen::closure::Closure::<dyn Fn()>::new(move || {
        safety.update(|s| {
            s.decide(now_s());
        });
    });
    if let Some(window) = web_sys::window() {
        use wasm_bindgen::JsCast;
        window
            .set_interval_with_callback_and_timeout_and_arguments_0(tick.as_ref().unchecked_ref(), 250)
            .ok();
    }
    // The interval runs for the life of the page.
    tick.forget();
}

/// Which bridge the page reads: its own (`/ws` of the page's origin) or an address the user enters
/// (that bridge must allow this page's origin: `--allow-origin`).
#[component]
fn BridgeAddress(link: StoredValue<BridgeLink, LocalStorage>) -> impl IntoView {
    let current = RwSignal::new(link.with_value(BridgeLink::url));
    let problem = RwSignal::new(None::<String>);
    let input_ref = NodeRef::<leptos::html::Input>::new();
    let connect = move || {
        let Some(input) = input_ref.get_untracked() else {
            return;
        };
        let secure = web_sys::window()
            .and_then(|w| w.location().protocol().ok())
            .is_some_and(|p| p == "https:");
        let typed = input.value();
        let choice = if typed.trim().is_empty() {
            Ok(None)
        } else {
            crate::connection::bridge_url_from_input(&typed, secure).map(Some)
        };
        match choice {
            Ok(url) => {
                problem.set(None);
                link.with_value(|link| {
                    link.switch_to(url);
                    current.set(link.url());
                });
            }
            Err(message) => problem.set(Some(message)),
        }
    };
    view! {
        <form class="bridge-address" on:submit=move |event: leptos::ev::SubmitEvent| {
            event.prevent_default();
            connect();
        }>
            <input node_ref=input_ref type="text" size="24" placeholder="bridge (empty: this page's)"
                title=move || format!("reading {}", current.get()) />
            <button type="submit">"connect"</button>
            {move || problem.get().map(|p| view! { <span class="flag bad">{p}</span> })}
        </form>
    }
}

/// A hub's cells: which one the panels show, each with its state (only shown for a hub).
#[component]
fn CellPicker(live: Live, link: StoredValue<BridgeLink, LocalStorage>) -> impl IntoView {
    let label = |cell: &cobotsense_core::protocol::Cell| {
        let source = cell.source.map_or("", |s| s.name());
        match cell.online {
            true => format!("{} · {source}", cell.name),
            false => format!("{} (offline)", cell.name),
        }
    };
    view! {
        <label class="cell-picker">
            "cell "
            <select on:change=move |e| link.with_value(|link| link.watch_cell(&event_target_value(&e)))>
                {move || live.cells.with(|choice| {
                    let shown = choice.shown().map(str::to_owned);
                    choice.cells.iter().map(|cell| {
                        let selected = shown.as_deref() == Some(cell.name.as_str());
                        view! {
                            <option value=cell.name.clone() selected=selected data-online=cell.online.to_string()>
                                {label(cell)}
                            </option>
                        }
                    }).collect::<Vec<_>>()
                })}
            </select>
            {move || live.cells.with(|c| c.warning()).map(|w| view! { <span class="flag bad">{w}</span> })}
        </label>
    }
}

/// Switches the simulator's scenario (only shown for a simulating bridge).
#[component]
fn ScenarioPicker(link: StoredValue<BridgeLink, LocalStorage>) -> impl IntoView {
    let on_change = move |event: leptos::ev::Event| {
        if let Ok(scenario) = event_target_value(&event).parse::<Scenario>() {
            link.with_value(|link| link.send_scenario(scenario));
        }
    };
    view! {
        <label class="scenario">
            "scenario "
            <select on:change=on_change>
                <option value="" selected>"(as started)"</option>
                {Scenario::ALL.map(|s| view! { <option value=s.name()>{s.name()}</option> }).to_vec()}
            </select>
        </label>
    }
}

/// The bridge link at a glance: coloured dot, state word, and what is happening.
#[component]
pub fn ConnectionBadge(connection: RwSignal<Connection>) -> impl IntoView {
    view! {
        <div class="connection" data-state=move || connection.with(Connection::label)>
            <span class="dot"></span>
            <span class="label">{move || connection.with(Connection::label)}</span>
            <span class="detail">{move || connection.with(Connection::describe)}</span>
        </div>
    }
}

#[component]
fn Panel(id: &'static str, title: &'static str, children: Children) -> impl IntoView {
    view! {
        <section class="panel" id=id>
            <h2>{title}</h2>
            {children()}
        </section>
    }
}
