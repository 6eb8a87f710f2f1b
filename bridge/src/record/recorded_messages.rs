//! Reading the published messages back out of a JSON recording (`--record`, the default profile): the
//! `/hcsr04`, `/tof` and `/status` channels hold each sample and status exactly as `/ws` sent it; the
//! input of `cobotsense export --ros2`.

use std::path::Path;

use anyhow::{Context, Result, bail};
use cobotsense_core::protocol::Message;

use super::raw_lines::{read_recording, visit_messages};
use crate::channels::Topic;

/// The samples and statuses of a JSON recording, in the order they were written (the order the bridge
/// published them).
pub fn read_recorded_messages(path: &Path) -> Result<Vec<Message>> {
    let own_topics = [Topic::Hcsr04, Topic::Tof, Topic::Status].map(Topic::name);
    let mut messages = Vec::new();
    visit_messages(&read_recording(path)?, path, |message| {
        let topic = message.channel.topic.as_str();
        if !own_topics.contains(&topic) || message.channel.message_encoding != "json" {
            return Ok(());
        }
        let text = std::str::from_utf8(&message.data)
            .with_context(|| format!("{}: a {topic} message is not UTF-8", path.display()))?;
        let decoded = Message::from_json(text)
            .with_context(|| format!("{}: a {topic} message is not a /ws message", path.display()))?;
        messages.push(decoded);
        Ok(())
    })?;
    if messages.is_empty() {
        bail!(
            "{} holds no JSON /hcsr04, /tof or /status message (is it a `--record` file of the json profile?)",
            path.display()
        );
    }
    Ok(messages)
}
