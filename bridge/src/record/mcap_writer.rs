//! An MCAP file being written, for both `--record` profiles (`mcap_file.rs`, `ros2/recording.rs`): the
//! file, the `mcap` writer, and the sequence number each message carries; log and publish time are the
//! message's `t_ns`.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::Path;

use anyhow::{Context, Result};

pub struct McapWriter {
    writer: mcap::Writer<BufWriter<File>>,
    sequence: u32,
}

impl McapWriter {
    /// A new file at `path`, written with `options` (the profile's header).
    pub fn create(path: &Path, options: mcap::WriteOptions) -> Result<Self> {
        let file =
            File::create(path).with_context(|| format!("cannot create the recording {}", path.display()))?;
        let writer = options
            .create(BufWriter::new(file))
            .context("starting the MCAP recording")?;
        Ok(Self { writer, sequence: 0 })
    }

    pub fn add_schema(&mut self, name: &str, encoding: &str, data: &[u8]) -> Result<u16> {
        Ok(self.writer.add_schema(name, encoding, data)?)
    }

    /// A channel on `topic` with `schema_id`'s messages in `encoding`, no metadata.
    pub fn add_channel(&mut self, schema_id: u16, topic: &str, encoding: &str) -> Result<u16> {
        Ok(self
            .writer
            .add_channel(schema_id, topic, encoding, &BTreeMap::new())?)
    }

    /// One message on `channel_id` at `t_ns`.
    pub fn write(&mut self, channel_id: u16, t_ns: u64, data: &[u8]) -> Result<()> {
        self.sequence = self.sequence.wrapping_add(1);
        let header = mcap::records::MessageHeader {
            channel_id,
            sequence: self.sequence,
            log_time: t_ns,
            publish_time: t_ns,
        };
        Ok(self.writer.write_to_known_channel(&header, data)?)
    }

    /// Writes the summary and footer; the file is complete after this.
    pub fn finish(&mut self) -> Result<()> {
        self.writer.finish().context("finishing the MCAP recording")?;
        Ok(())
    }
}
