//! CSV output shared by the offline tools, row by row; fields that cannot be computed are empty
//! (docs/cli.md, `cobotsense_core::experiments::csv_field`).

use std::io::Write;
use std::path::Path;

use anyhow::{Context, Result};

/// A CSV file being written row by row.
pub struct CsvWriter {
    out: std::io::BufWriter<std::fs::File>,
    path: String,
}

impl CsvWriter {
    pub fn create(path: &Path, header: &str) -> Result<Self> {
        let file =
            std::fs::File::create(path).with_context(|| format!("cannot create {}", path.display()))?;
        let mut writer = Self {
            out: std::io::BufWriter::new(file),
            path: path.display().to_string(),
        };
        writer.row(&[header.to_owned()])?;
        Ok(writer)
    }

    pub fn row(&mut self, fields: &[String]) -> Result<()> {
        writeln!(self.out, "{}", fields.join(",")).with_context(|| format!("writing {}", self.path))
    }

    pub fn finish(mut self) -> Result<()> {
        self.out.flush().with_context(|| format!("writing {}", self.path))
    }
}
