//! Which cell the page shows when its bridge is a `cobotsense hub` (many cells over Zenoh): the hub's
//! cell list, the user's pick (or the first online cell), and whether a message is for the panels.
//! A plain bridge sends no list and no cell names: then every message is.

use cobotsense_core::protocol::{Cell, Message};

#[derive(Debug, Clone, Default, PartialEq)]
pub struct CellChoice {
    pub cells: Vec<Cell>,
    /// The user's pick; `None` = the first online cell.
    picked: Option<String>,
}

impl CellChoice {
    /// The hub's new list.
    pub fn update(&mut self, cells: Vec<Cell>) {
        self.cells = cells;
    }

    /// The user picked `name`; true when that changes which cell is shown.
    pub fn pick(&mut self, name: &str) -> bool {
        let before = self.shown().map(str::to_owned);
        self.picked = Some(name.to_owned());
        before.as_deref() != self.shown()
    }

    /// The cell on the panels: the pick if the hub lists it, else the first online cell.
    pub fn shown(&self) -> Option<&str> {
        let listed = |name: &str| self.cells.iter().any(|c| c.name == name);
        match &self.picked {
            Some(name) if listed(name) => Some(name.as_str()),
            _ => self
                .cells
                .iter()
                .find(|c| c.online)
                .or(self.cells.first())
                .map(|c| c.name.as_str()),
        }
    }

    pub fn shown_cell(&self) -> Option<&Cell> {
        let name = self.shown()?;
        self.cells.iter().find(|c| c.name == name)
    }

    /// Is `message` for the panels? From a hub, only the shown cell's; from a bridge, all.
    pub fn accepts(&self, message: &Message) -> bool {
        match (message.cell(), self.shown()) {
            (None, _) => true,
            (Some(cell), Some(shown)) => cell == shown,
            (Some(_), None) => false,
        }
    }

    /// One line for the picker's note, when the shown cell is not live.
    pub fn warning(&self) -> Option<String> {
        let cell = self.shown_cell()?;
        (!cell.online).then(|| {
            format!(
                "cell {} is offline: its bridge stopped or the link is down",
                cell.name
            )
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use cobotsense_core::protocol::{Hcsr04Sample, Source};

    fn cell(name: &str, online: bool) -> Cell {
        Cell {
            name: name.into(),
            online,
            source: Some(Source::Simulator),
            last_t_ns: None,
        }
    }

    fn sample_from(cell: Option<&str>) -> Message {
        let json = r#"{"type":"hcsr04","seq":1,"t_ns":1,"t1_us":null,"t2_us":null,"temp_c":null,"temp_assumed":true,"d1_m":null,"d2_m":null,"x_m":null,"y_m":null,"D_m":null,"dD_m":null,"valid":false,"in_beam":false,"problem":null}"#;
        let Ok(Message::Hcsr04(sample)) = Message::from_json(json) else {
            panic!()
        };
        let message = Message::Hcsr04(Hcsr04Sample { ..sample });
        match cell {
            Some(cell) => message.with_cell(cell),
            None => message,
        }
    }

    #[test]
    fn a_plain_bridges_messages_are_all_shown() {
        let choice = CellChoice::default();
        assert!(choice.accepts(&sample_from(None)));
        assert_eq!(choice.shown(), None);
    }

    #[test]
    fn a_hub_shows_the_first_online_cell_until_the_user_picks_and_keeps_the_pick_offline() {
        let mut choice = CellChoice::default();
        choice.update(vec![cell("a", false), cell("b", true)]);
        assert_eq!(choice.shown(), Some("b"));
        assert!(choice.accepts(&sample_from(Some("b"))));
        assert!(!choice.accepts(&sample_from(Some("a"))));
        assert!(choice.pick("a"));
        assert!(!choice.pick("a"), "same cell");
        assert_eq!(choice.shown(), Some("a"));
        assert!(choice.warning().unwrap().contains("cell a is offline"));
        // The pick survives a new list; a pick the hub does not know falls back.
        choice.update(vec![cell("a", true), cell("b", true)]);
        assert_eq!(choice.shown(), Some("a"));
        assert_eq!(choice.warning(), None);
        choice.pick("zz");
        assert_eq!(choice.shown(), Some("a"));
    }
}
