//! The page: header with the bridge connection, and the main panels.

use leptos::prelude::*;

use crate::connection::Connection;
use crate::{bridge_socket, test_hook};

#[component]
pub fn App() -> impl IntoView {
    let connection = RwSignal::new(Connection::Connecting { attempt: 1 });
    bridge_socket::connect(connection);
    if let Err(error) = test_hook::install(connection) {
        leptos::logging::error!("cannot install window.cobotsense: {error:?}");
    }
    view! {
        <header class="topbar">
            <h1>"cobotsense"</h1>
            <ConnectionBadge connection=connection />
        </header>
        <main class="panels">
            <Panel id="camera" title="Camera and tracking">
                <p class="empty">"No video source yet."</p>
            </Panel>
            <Panel id="sonar" title="HC-SR04 sonar pair">
                <p class="empty">"No sonar samples from the bridge."</p>
            </Panel>
            <Panel id="tof" title="TOF board pose">
                <p class="empty">"No TOF samples from the bridge."</p>
            </Panel>
            <Panel id="cloud" title="Point cloud">
                <p class="empty">"No depth source yet."</p>
            </Panel>
        </main>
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
