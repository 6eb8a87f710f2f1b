//! The hub's table of cells: which are online (their liveliness token), where their samples come from
//! and when the last one arrived; changes that pages should hear about come back as `true`.
//!
//! The token is the authority on whether a cell is up. Samples and liveliness reach the hub on two
//! subscribers, so a sample sent just before a bridge stopped can be handled after its token went: it
//! must not bring the cell back. Only a cell whose token has not been heard of yet (its samples
//! overtook the token at start) is taken to be up because it speaks.

use std::collections::{BTreeMap, BTreeSet};

use cobotsense_core::protocol::{Cell, Cells, Message, Source};

use crate::bus::CellName;

#[derive(Debug, Default)]
pub struct CellTable {
    cells: BTreeMap<CellName, Cell>,
    /// Cells whose liveliness token has been seen to appear or go: from then on it alone says online.
    token_known: BTreeSet<CellName>,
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
        self.token_known.insert(name.clone());
        let cell = self.entry(name);
        let changed = cell.online != online;
        cell.online = online;
        changed
    }

    /// A message from the cell arrived; true when pages should get a new list (a cell heard of for the
    /// first time, or its source became known or changed). A message implies the cell is up only while
    /// its token has not been heard of (see the module doc).
    pub fn heard(&mut self, name: &CellName, message: &Message) -> bool {
        let is_new = !self.cells.contains_key(name);
        let token_known = self.token_known.contains(name);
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
        let woke = !token_known && !cell.online;
        if woke {
            cell.online = true;
        }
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

    impl CellTable {
        fn message_for(&self, name: &CellName) -> &Cell {
            &self.cells[name]
        }
    }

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
            code: None,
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
        // A late message from a cell whose token went does not bring it back; its token does.
        assert!(!table.heard(&a, &status(Source::Simulator)));
        assert!(!table.message_for(&a).online);
        assert!(table.set_online(&a, true));
        assert!(table.message_for(&a).online);
    }

    #[test]
    fn a_cell_heard_before_its_token_is_up_until_the_token_goes() {
        let c: CellName = "c".parse().unwrap();
        let mut table = CellTable::default();
        assert!(table.heard(&c, &status(Source::Simulator)));
        assert!(table.message_for(&c).online);
        assert!(!table.set_online(&c, true), "the token only confirms it");
        assert!(table.set_online(&c, false));
        assert!(!table.heard(&c, &status(Source::Simulator)));
        assert!(!table.message_for(&c).online);
    }
}
