//! The MCAP file of `--record FILE --record-profile ros2` and of `cobotsense export --ros2`: MCAP's ROS 2
//! profile (header profile `ros2`; every channel a `ros2msg` schema and `cdr` messages), the topics of
//! `topics.rs`, all declared when the file is created. Raw serial lines are not in it (no ROS 2 type
//! carries them as they are): such a file does not `--replay`.

use std::collections::{BTreeMap, HashMap};
use std::path::Path;

use anyhow::Result;
use cobotsense_core::protocol::Message;

use super::topics::{RangeSpec, Ros2Topic, ros2_messages};
use crate::record::mcap_writer::McapWriter;

pub struct Ros2Recording {
    writer: McapWriter,
    channels: HashMap<Ros2Topic, u16>,
    spec: RangeSpec,
    /// Messages written, per topic.
    counts: BTreeMap<&'static str, u64>,
}

impl Ros2Recording {
    /// A new file at `path`; `spec` gives every `Range` its cone and rated range.
    pub fn create(path: &Path, spec: RangeSpec) -> Result<Self> {
        let options = mcap::WriteOptions::new()
            .profile("ros2")
            .library(concat!("cobotsense ", env!("CARGO_PKG_VERSION")));
        let mut writer = McapWriter::create(path, options)?;
        let mut schemas = HashMap::new();
        let mut channels = HashMap::new();
        for topic in Ros2Topic::ALL {
            let def = topic.message_type();
            let schema_id = match schemas.get(def.name) {
                Some(id) => *id,
                None => {
                    let id = writer.add_schema(def.name, "ros2msg", def.complete_definition().as_bytes())?;
                    schemas.insert(def.name, id);
                    id
                }
            };
            channels.insert(topic, writer.add_channel(schema_id, topic.name(), "cdr")?);
        }
        Ok(Self {
            writer,
            channels,
            spec,
            counts: BTreeMap::new(),
        })
    }

    /// A message (sample or status) as published, on its ROS 2 topics.
    pub fn message(&mut self, message: &Message) -> Result<()> {
        for out in ros2_messages(message, &self.spec)? {
            let Some(&channel_id) = self.channels.get(&out.topic) else {
                continue;
            };
            self.writer.write(channel_id, out.t_ns, &out.data)?;
            *self.counts.entry(out.topic.name()).or_default() += 1;
        }
        Ok(())
    }

    /// How many messages each topic got so far.
    pub fn counts(&self) -> &BTreeMap<&'static str, u64> {
        &self.counts
    }

    /// Writes the summary and footer; the file is complete after this.
    pub fn finish(&mut self) -> Result<()> {
        self.writer.finish()
    }
}
