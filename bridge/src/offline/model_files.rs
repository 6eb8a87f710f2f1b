//! Finding and reading a model for the offline tools: `--model` names a folder (the default card of the
//! task inside it), a card (`.json`) or an ONNX file with its card beside it; without `--model`,
//! `$COBOTSENSE_MODELS`, then `public/models` and `dist/models` under the working directory, then `models`
//! beside the binary (`crate::assets`).

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use cobotsense_core::models::card::LabelSource;
use cobotsense_core::models::{Labels, ModelCard, Task};

use crate::assets::AssetKind;

/// A model's card, weights and labels, read from disk.
pub struct ModelFiles {
    pub card: ModelCard,
    pub card_path: PathBuf,
    pub onnx: Vec<u8>,
    pub labels: Labels,
}

/// The card that `--model DIR` means for each task.
fn default_card(task: Task) -> &'static str {
    match task {
        Task::Classify => "efficientnet_lite0.json",
        Task::Detect => "person_ssdlite_mbv2.json",
    }
}

fn default_dir() -> Result<PathBuf> {
    crate::assets::find(AssetKind::Models, None, None)?.context(
        "no models folder found (looked for $COBOTSENSE_MODELS, ./public/models, ./dist/models, \
         <folder of the binary>/models): pass --model DIR_OR_FILE, or make the models with scripts/models.sh",
    )
}

fn card_path(model: Option<&Path>, task: Task) -> Result<PathBuf> {
    let path = match model {
        Some(path) => path.to_path_buf(),
        None => default_dir()?,
    };
    if path.is_dir() {
        let card = path.join(default_card(task));
        if !card.is_file() {
            bail!(
                "{} has no {} (the default {} model's card); name a card or ONNX file with --model",
                path.display(),
                default_card(task),
                task.name()
            );
        }
        return Ok(card);
    }
    match path.extension().and_then(|e| e.to_str()) {
        Some("json") => Ok(path),
        Some("onnx") => {
            let card = path.with_extension("json");
            if !card.is_file() {
                bail!(
                    "{} has no model card beside it: write {} (input, normalisation, labels, outputs; \
                     see docs/models.md)",
                    path.display(),
                    card.display()
                );
            }
            Ok(card)
        }
        _ if !path.exists() => bail!("{} does not exist", path.display()),
        _ => bail!(
            "{}: expected a folder, a model card (.json) or an ONNX file (.onnx)",
            path.display()
        ),
    }
}

impl ModelFiles {
    /// Reads the model `--model` names (or the default one) for `task`.
    pub fn load(model: Option<&Path>, task: Task) -> Result<Self> {
        let card_path = card_path(model, task)?;
        let text = std::fs::read_to_string(&card_path)
            .with_context(|| format!("cannot read {}", card_path.display()))?;
        let card = ModelCard::from_json(&text).with_context(|| format!("{}", card_path.display()))?;
        if card.task() != task {
            bail!(
                "{} is a {} model; this command needs a {} model",
                card_path.display(),
                card.task().name(),
                task.name()
            );
        }
        let beside = |file: &str| card_path.parent().unwrap_or(Path::new(".")).join(file);
        let onnx_path = beside(&card.file);
        let onnx = std::fs::read(&onnx_path).with_context(|| {
            format!(
                "cannot read the model {} named by {} (make it with scripts/models.sh)",
                onnx_path.display(),
                card_path.display()
            )
        })?;
        let labels_text = match &card.labels {
            LabelSource::File(file) => Some(
                std::fs::read_to_string(beside(file))
                    .with_context(|| format!("cannot read the labels {}", beside(file).display()))?,
            ),
            LabelSource::Inline(_) => None,
        };
        let labels = Labels::from_source(&card.labels, labels_text.as_deref())?;
        Ok(Self {
            card,
            card_path,
            onnx,
            labels,
        })
    }

    /// What went wrong loading this model, naming its files.
    pub fn context(&self) -> String {
        format!("model {} ({})", self.card.name, self.card_path.display())
    }
}
