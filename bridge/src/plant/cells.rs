//! The hub's table of cells: which are online (their liveliness token), where their samples come from
//! and when the last one arrived; changes that pages should hear about come back as `true`.

use std::collections::BTreeMap;

use cobotsense_core::protocol::{Cell, Cells, Message, Source};

use crate::bus::CellName;

#[derive(Debug, Default)]
pub struct CellTable {
    cells: BTreeMap<CellName, Cell>,
}

impl CellTable {
    fn entry(&mut self, name: &CellName) -> &mut Cell {
        self.cells.entry(name.clone()).or_insert_with(|| Cell {
            name: name.to_string(),
            online: false,
            source: None,
            last_t_ns: None,
        })
    }

    /// The cell's token appeared (`true`) or went (`false`); true when that is news.
    pub fn set_online(&mut self, name: &CellName, online: bool) -> bool {
        let cell = self.entry(name);
        let changed = cell.online != online;
        cell.online = online;
        changed
    }

    /// A message from the cell arrived; true when pages should get a new list (a cell heard of for the
    /// first time, or its source became known or changed). A message implies the cell is up.
    pub fn heard(&mut self, name: &CellName, message: &Message) -> bool {
        let is_new = !self.cells.contains_key(name);
        let cell = self.entry(name);
        let (t_ns, source): (Option<u64>, Option<Source>) = match message {
            Message::Hcsr04(sample) => (Some(sample.t_ns), None),
            Message::Tof(sample) => (Some(sample.t_ns), None),
            Message::Status(status) => (Some(status.t_ns), Some(status.source)),
            _ => (None, None),
        };
        if t_ns.is_some() {
            cell.last_t_ns = t_ns;
        }
        let source_changed = source.is_some() && source != cell.source;
        if source_changed {
            cell.source = source;
        }
        let woke = !cell.online;
        cell.online = true;
        is_new || source_changed || woke
    }

    pub fn message(&self) -> Message {
        Message::Cells(Cells {
            cells: self.cells.values().cloned().collect(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use cobotsense_core::protocol::{Level, Status};

    fn status(source: Source) -> Message {
        Message::Status(Status {
            t_ns: 7,
            source,
            level: Level::Info,
            message: "up".into(),
            stream: None,
            port: None,
            lines_ok: 0,
            lines_bad: 0,
            dropped: 0,
            cell: None,
        })
    }

    #[test]
    fn cells_come_online_learn_their_source_and_go_offline() {
        let (a, b): (CellName, CellName) = ("a".parse().unwrap(), "b".parse().unwrap());
        let mut table = CellTable::default();
        assert!(table.set_online(&b, true));
        assert!(!table.set_online(&b, true), "no news");
        assert!(table.heard(&a, &status(Source::Simulator)), "a new cell");
        assert!(!table.heard(&a, &status(Source::Simulator)), "nothing changed");
        assert!(
            table.heard(&b, &status(Source::Serial)),
            "b's source is now known"
        );
        assert!(table.set_online(&a, false));
        let Message::Cells(list) = table.message() else {
            panic!()
        };
        let summary: Vec<_> = list
            .cells
            .iter()
            .map(|c| (c.name.as_str(), c.online, c.source))
            .collect();
        assert_eq!(
            summary,
            [
                ("a", false, Some(Source::Simulator)),
                ("b", true, Some(Source::Serial))
            ]
        );
        assert_eq!(list.cells[0].last_t_ns, Some(7));
        // A late message from a cell marked offline brings it back.
        assert!(table.heard(&a, &status(Source::Simulator)));
    }
}
