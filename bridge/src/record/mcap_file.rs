//! The MCAP file of `--record`: `/serial/<port>` raw lines and the derived channels of
//! [`crate::channels`] (the ones Foxglove gets live), each with its JSON Schema.

use std::collections::HashMap;
use std::path::Path;

use anyhow::Result;
use cobotsense_core::protocol::Message;

use super::mcap_writer::McapWriter;
use super::raw_topic;
use crate::channels::{self, Topic};

pub struct McapRecording {
    writer: McapWriter,
    raw_schema: u16,
    /// Raw `/serial/<port>` channels, added as ports appear.
    raw_channels: HashMap<String, u16>,
    derived: HashMap<Topic, u16>,
}

impl McapRecording {
    pub fn create(path: &Path) -> Result<Self> {
        let mut writer = McapWriter::create(path, mcap::WriteOptions::default())?;
        let raw_schema = writer.add_schema(
            "cobotsense.SerialLine",
            "jsonschema",
            channels::serial_line_schema().as_bytes(),
        )?;
        let mut derived = HashMap::new();
        for topic in Topic::ALL {
            let schema_id =
                writer.add_schema(topic.schema_name(), "jsonschema", topic.schema().as_bytes())?;
            derived.insert(topic, writer.add_channel(schema_id, topic.name(), "json")?);
        }
        Ok(Self {
            writer,
            raw_schema,
            raw_channels: HashMap::new(),
            derived,
        })
    }

    /// One raw line from `source` as received at `t_ns`.
    pub fn raw_line(&mut self, source: &str, line: &[u8], t_ns: u64) -> Result<()> {
        let topic = raw_topic(source);
        let channel_id = match self.raw_channels.get(&topic) {
            Some(id) => *id,
            None => {
                let id = self.writer.add_channel(self.raw_schema, &topic, "json")?;
                self.raw_channels.insert(topic, id);
                id
            }
        };
        let json = channels::serial_line_json(line, t_ns);
        self.writer.write(channel_id, t_ns, json.as_bytes())
    }

    /// A derived message (sample or status) as sent on `/ws`, on its channels.
    pub fn message(&mut self, message: &Message, json: &str) -> Result<()> {
        for on_channel in channels::channel_messages(message, json) {
            if let Some(&channel_id) = self.derived.get(&on_channel.topic) {
                self.writer
                    .write(channel_id, on_channel.t_ns, on_channel.payload.as_bytes())?;
            }
        }
        Ok(())
    }

    /// Writes the summary and footer; the file is complete after this.
    pub fn finish(&mut self) -> Result<()> {
        self.writer.finish()
    }
}
