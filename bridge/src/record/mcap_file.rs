//! The MCAP file of `--record`: `/serial/<port>` raw lines and the derived `/hcsr04`, `/tof`, `/status`
//! channels, each with its JSON Schema.

use std::collections::{BTreeMap, HashMap};
use std::fs::File;
use std::io::BufWriter;
use std::path::Path;

use anyhow::{Context, Result};
use cobotsense_core::protocol::Message;

use super::{raw_topic, schemas};

pub struct McapRecording {
    writer: mcap::Writer<BufWriter<File>>,
    raw_schema: u16,
    channels: HashMap<String, u16>,
    sequence: u32,
}

impl McapRecording {
    pub fn create(path: &Path) -> Result<Self> {
        let file =
            File::create(path).with_context(|| format!("cannot create the recording {}", path.display()))?;
        let mut writer = mcap::Writer::new(BufWriter::new(file)).context("starting the MCAP recording")?;
        let raw_schema = writer.add_schema(
            "cobotsense.SerialLine",
            "jsonschema",
            schemas::SERIAL_LINE.as_bytes(),
        )?;
        let mut channels = HashMap::new();
        for (topic, name, schema) in schemas::DERIVED {
            let schema_id = writer.add_schema(name, "jsonschema", schema.as_bytes())?;
            channels.insert(
                topic.to_owned(),
                writer.add_channel(schema_id, topic, "json", &BTreeMap::new())?,
            );
        }
        Ok(Self {
            writer,
            raw_schema,
            channels,
            sequence: 0,
        })
    }

    fn write(&mut self, channel_id: u16, t_ns: u64, data: &[u8]) -> Result<()> {
        self.sequence = self.sequence.wrapping_add(1);
        let header = mcap::records::MessageHeader {
            channel_id,
            sequence: self.sequence,
            log_time: t_ns,
            publish_time: t_ns,
        };
        Ok(self.writer.write_to_known_channel(&header, data)?)
    }

    /// One raw line from `source` as received at `t_ns`.
    pub fn raw_line(&mut self, source: &str, line: &[u8], t_ns: u64) -> Result<()> {
        let topic = raw_topic(source);
        let channel_id = match self.channels.get(&topic) {
            Some(id) => *id,
            None => {
                let id = self
                    .writer
                    .add_channel(self.raw_schema, &topic, "json", &BTreeMap::new())?;
                self.channels.insert(topic, id);
                id
            }
        };
        let json = serde_json::json!({ "line": String::from_utf8_lossy(line), "t_ns": t_ns }).to_string();
        self.write(channel_id, t_ns, json.as_bytes())
    }

    /// A derived message (sample or status) as sent on `/ws`.
    pub fn message(&mut self, message: &Message, json: &str) -> Result<()> {
        let (topic, t_ns) = match message {
            Message::Hcsr04(sample) => ("/hcsr04", sample.t_ns),
            Message::Tof(sample) => ("/tof", sample.t_ns),
            Message::Status(status) => ("/status", status.t_ns),
            Message::Hello(_) | Message::Control(_) => return Ok(()),
        };
        let Some(&channel_id) = self.channels.get(topic) else {
            return Ok(());
        };
        self.write(channel_id, t_ns, json.as_bytes())
    }

    /// Writes the summary and footer; the file is complete after this.
    pub fn finish(&mut self) -> Result<()> {
        self.writer.finish().context("finishing the MCAP recording")?;
        Ok(())
    }
}
