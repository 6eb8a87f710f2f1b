//! Class names, index = model output column.

use super::ModelError;
use super::card::LabelSource;

/// Class names in output order.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Labels(Vec<String>);

impl Labels {
    /// One name per line (a trailing newline and `\r\n` endings are fine). Names are kept as written.
    pub fn parse(text: &str) -> Result<Self, ModelError> {
        let names: Vec<String> = text
            .lines()
            .map(|line| line.trim_end_matches('\r').to_owned())
            .collect();
        if names.is_empty() {
            return Err(ModelError::Card("labels file is empty".into()));
        }
        Ok(Self(names))
    }

    /// The card's labels: inline ones directly, a file's from `file_text` (the caller reads the file the
    /// card names; core does no I/O).
    pub fn from_source(source: &LabelSource, file_text: Option<&str>) -> Result<Self, ModelError> {
        match (source, file_text) {
            (LabelSource::Inline(names), _) if !names.is_empty() => Ok(Self(names.clone())),
            (LabelSource::Inline(_), _) => Err(ModelError::Card("inline labels are empty".into())),
            (LabelSource::File(_), Some(text)) => Self::parse(text),
            (LabelSource::File(file), None) => {
                Err(ModelError::Card(format!("labels file {file:?} was not given")))
            }
        }
    }

    pub fn len(&self) -> usize {
        self.0.len()
    }

    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// The name of class `id`; `"class <id>"` past the end.
    pub fn name(&self, id: usize) -> String {
        self.0.get(id).cloned().unwrap_or_else(|| format!("class {id}"))
    }
}
