//! Where the model and media files are found (they are never embedded in the binary): the bridge serves
//! them at `/models/*` and `/media/*`, the offline tools read the models. The first folder that exists
//! of: the flag (`--models DIR` / `--media DIR`), the variable (`$COBOTSENSE_MODELS` /
//! `$COBOTSENSE_MEDIA`), `<--static DIR>/models` when serving a folder, `./public/models`,
//! `./dist/models`, `<folder of the binary>/models` (`media` likewise).

use std::path::{Path, PathBuf};

use anyhow::{Result, bail};

/// The two kinds of files that stay files.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AssetKind {
    Models,
    Media,
}

impl AssetKind {
    /// The folder's name (and the URL prefix it is served under).
    pub fn folder(self) -> &'static str {
        match self {
            Self::Models => "models",
            Self::Media => "media",
        }
    }

    fn variable(self) -> &'static str {
        match self {
            Self::Models => "COBOTSENSE_MODELS",
            Self::Media => "COBOTSENSE_MEDIA",
        }
    }

    fn flag(self) -> &'static str {
        match self {
            Self::Models => "--models",
            Self::Media => "--media",
        }
    }

    /// What makes the folder's files, for messages.
    pub fn made_by(self) -> &'static str {
        match self {
            Self::Models => "scripts/models.sh",
            Self::Media => "scripts/media.sh",
        }
    }
}

/// What the lookup starts from: the flag, the variable, the served folder, the binary's folder.
struct Lookup<'a> {
    flag: Option<&'a Path>,
    variable: Option<PathBuf>,
    static_dir: Option<&'a Path>,
    binary_dir: Option<PathBuf>,
}

impl Lookup<'_> {
    /// The folders looked at, in order (the flag's and the variable's are checked to exist: a name
    /// given on purpose that is not there is an error, not a silent fallback).
    fn candidates(self, kind: AssetKind) -> Result<Vec<PathBuf>> {
        if let Some(dir) = self.flag {
            if !dir.is_dir() {
                bail!("{} {}: no such folder", kind.flag(), dir.display());
            }
            return Ok(vec![dir.to_owned()]);
        }
        if let Some(dir) = self.variable {
            if !dir.is_dir() {
                bail!("${}={}: no such folder", kind.variable(), dir.display());
            }
            return Ok(vec![dir]);
        }
        let mut folders: Vec<PathBuf> = self
            .static_dir
            .map(|dir| dir.join(kind.folder()))
            .into_iter()
            .collect();
        folders.push(Path::new("public").join(kind.folder()));
        folders.push(Path::new("dist").join(kind.folder()));
        folders.extend(self.binary_dir.map(|dir| dir.join(kind.folder())));
        Ok(folders)
    }
}

/// The folder `kind`'s files come from, or `None` when no candidate exists.
pub fn find(kind: AssetKind, flag: Option<&Path>, static_dir: Option<&Path>) -> Result<Option<PathBuf>> {
    let lookup = Lookup {
        flag,
        variable: std::env::var_os(kind.variable())
            .filter(|dir| !dir.is_empty())
            .map(PathBuf::from),
        static_dir,
        binary_dir: std::env::current_exe()
            .ok()
            .and_then(|exe| exe.parent().map(Path::to_owned)),
    };
    Ok(lookup.candidates(kind)?.into_iter().find(|dir| dir.is_dir()))
}

/// The lookup order as one line, for errors and `--help`.
pub fn describe(kind: AssetKind) -> String {
    let folder = kind.folder();
    format!(
        "{}, ${}, <--static DIR>/{folder}, ./public/{folder}, ./dist/{folder}, <folder of the binary>/{folder}",
        kind.flag(),
        kind.variable()
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lookup<'a>(
        flag: Option<&'a Path>,
        variable: Option<&str>,
        static_dir: Option<&'a Path>,
    ) -> Lookup<'a> {
        Lookup {
            flag,
            variable: variable.map(PathBuf::from),
            static_dir,
            binary_dir: Some("/opt/cobotsense".into()),
        }
    }

    #[test]
    fn a_named_folder_must_exist_and_wins() {
        let here = std::env::temp_dir();
        let found =
            lookup(Some(&here), Some("/elsewhere"), Some(Path::new("/srv"))).candidates(AssetKind::Models);
        assert_eq!(found.unwrap(), std::slice::from_ref(&here));
        let error = lookup(Some(Path::new("/nonexistent/media")), None, None).candidates(AssetKind::Media);
        assert_eq!(
            error.unwrap_err().to_string(),
            "--media /nonexistent/media: no such folder"
        );
        let from_variable = lookup(None, Some(here.to_str().unwrap()), None).candidates(AssetKind::Models);
        assert_eq!(from_variable.unwrap(), [here]);
        let error = lookup(None, Some("/nonexistent/m"), None).candidates(AssetKind::Models);
        assert_eq!(
            error.unwrap_err().to_string(),
            "$COBOTSENSE_MODELS=/nonexistent/m: no such folder"
        );
    }

    #[test]
    fn the_search_order_is_the_documented_one() {
        let order = lookup(None, None, Some(Path::new("/srv/app")))
            .candidates(AssetKind::Models)
            .unwrap();
        let expected = [
            "/srv/app/models",
            "public/models",
            "dist/models",
            "/opt/cobotsense/models",
        ];
        assert_eq!(order, expected.map(PathBuf::from));
        let without_static = lookup(None, None, None).candidates(AssetKind::Media).unwrap();
        assert_eq!(
            without_static,
            ["public/media", "dist/media", "/opt/cobotsense/media"].map(PathBuf::from)
        );
    }
}
