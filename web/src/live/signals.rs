//! The live state as the page's signals: what the bridge last told it (link, sonar, TOF, status, a hub's
//! cells) and the experiment fed by its samples, each message routed into them as it arrives. The panels
//! and the test hook read these; `bridge_socket` hands over each message's text.

use cobotsense_core::protocol::{Message, Watch};
use cobotsense_core::ultrasonic::sonar::SonarGeometry;
use leptos::prelude::*;

use super::{LastStatus, SonarView, TofView};
use crate::cells::CellChoice;
use crate::connection::Connection;
use crate::lab::Lab;

/// Everything the bridge tells the page, as signals the UI reads.
#[derive(Debug, Clone, Copy)]
pub struct Live {
    pub connection: RwSignal<Connection>,
    pub sonar: RwSignal<SonarView>,
    /// The HC-SR04 pair as the bridge's `hello` describes it (the default pair until then, or from a hub).
    pub sonar_geometry: RwSignal<SonarGeometry>,
    pub tof: RwSignal<TofView>,
    pub status: RwSignal<LastStatus>,
    /// The experiment being run on the samples (fed every sample while it is active).
    pub lab: RwSignal<Lab>,
    /// A hub's cells and the one shown (empty for a plain bridge).
    pub cells: RwSignal<CellChoice>,
}

impl Default for Live {
    fn default() -> Self {
        Self::new()
    }
}

impl Live {
    pub fn new() -> Self {
        Self {
            connection: RwSignal::new(Connection::Connecting { attempt: 1 }),
            sonar: RwSignal::new(SonarView::default()),
            sonar_geometry: RwSignal::new(SonarGeometry::default()),
            tof: RwSignal::new(TofView::default()),
            status: RwSignal::new(None),
            lab: RwSignal::new(Lab::default()),
            cells: RwSignal::new(CellChoice::default()),
        }
    }

    /// Shows another of a hub's cells: the panels start afresh (no mixing of two cells' samples).
    pub fn pick_cell(&self, name: &str) {
        let changed = self.cells.try_update(|cells| cells.pick(name)).unwrap_or(false);
        if changed {
            self.clear_views();
        }
    }

    fn clear_views(&self) {
        self.sonar.set(SonarView::default());
        self.tof.set(TofView::default());
        self.status.set(None);
    }

    /// Routes one frame from the bridge; the text to send back, if any (a hub's page watches the cell it
    /// shows).
    pub fn on_text(&self, text: &str) -> Option<String> {
        let decoded = Message::from_json(text);
        self.connection
            .update(|connection| *connection = connection.after(&decoded));
        if let Ok(message) = &decoded
            && !self.cells.with_untracked(|cells| cells.accepts(message))
        {
            return None;
        }
        match decoded {
            Ok(Message::Cells(list)) => {
                let before = self.cells.with_untracked(|c| c.shown().map(str::to_owned));
                self.cells.update(|cells| cells.update(list.cells));
                let now = self.cells.with_untracked(|c| c.shown().map(str::to_owned));
                if now != before && before.is_some() {
                    self.clear_views();
                }
                if now != before {
                    return now.map(|cell| Message::Watch(Watch { cell }).to_json());
                }
            }
            Ok(Message::Hcsr04(sample)) => {
                if self.lab.with_untracked(Lab::is_active) {
                    self.lab.update(|lab| lab.on_sonar(&sample));
                }
                self.sonar.update(|view| view.push(sample));
            }
            Ok(Message::Tof(sample)) => {
                if self.lab.with_untracked(Lab::is_active) {
                    self.lab.update(|lab| lab.on_tof(&sample));
                }
                self.tof.update(|view| view.push(*sample));
            }
            Ok(Message::Status(status)) => self.status.set(Some(status)),
            Ok(Message::Hello(hello)) => self.sonar_geometry.set(hello.sonar.unwrap_or_default()),
            Ok(Message::Control(_) | Message::Watch(_)) | Err(_) => {}
        }
        None
    }
}
