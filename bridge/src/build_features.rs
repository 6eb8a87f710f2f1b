//! What this binary was built with. `make demo`'s bridge leaves out the image models (tract) and Zenoh so
//! that it builds in a few minutes; the subcommands and flags that need them stay (every `--help` is the
//! same in every build) and, used, say how to get a binary that has them.

use std::fmt;

/// A cargo feature of `cobotsense-bridge` that a build may leave out.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Feature {
    /// `models`: tract, for `classify`, `detect`, `experiment lighting` and `experiment tracking-table`.
    Models,
    /// `zenoh`: many cells (`bridge --zenoh`, `hub`, `router`).
    Zenoh,
}

impl Feature {
    pub const ALL: [Feature; 2] = [Feature::Models, Feature::Zenoh];

    fn what(self) -> &'static str {
        match self {
            Feature::Models => "the image models (tract)",
            Feature::Zenoh => "Zenoh",
        }
    }

    /// Whether this binary has it.
    pub fn built_in(self) -> bool {
        match self {
            Feature::Models => cfg!(feature = "models"),
            Feature::Zenoh => cfg!(feature = "zenoh"),
        }
    }

    /// The features this binary was built without (none in a release build).
    pub fn left_out() -> impl Iterator<Item = Feature> {
        Feature::ALL.into_iter().filter(|feature| !feature.built_in())
    }
}

/// The cargo feature's name.
impl fmt::Display for Feature {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Feature::Models => "models",
            Feature::Zenoh => "zenoh",
        })
    }
}

/// Ok where this binary has `feature`; otherwise the error for `what` (a subcommand or flag), saying
/// which build has it.
pub fn require(feature: Feature, what: &str) -> anyhow::Result<()> {
    if feature.built_in() {
        return Ok(());
    }
    Err(left_out_error(feature, what))
}

/// The error for `what` in a binary built without `feature`.
fn left_out_error(feature: Feature, what: &str) -> anyhow::Error {
    anyhow::anyhow!(
        "{what} needs {}, which this cobotsense binary was built without (cargo feature `{feature}`; \
         `make demo` builds a lighter bridge): build the full binary with scripts/build-bridge.sh \
         (or `cargo build --release -p cobotsense-bridge`)",
        feature.what()
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_missing_feature_is_a_clear_error_naming_the_full_build() {
        let text = left_out_error(Feature::Zenoh, "cobotsense hub").to_string();
        assert!(text.starts_with("cobotsense hub needs Zenoh,"), "{text}");
        assert!(
            text.contains("cargo feature `zenoh`") && text.contains("scripts/build-bridge.sh"),
            "{text}"
        );
        let text = left_out_error(Feature::Models, "cobotsense classify").to_string();
        assert!(
            text.starts_with("cobotsense classify needs the image models (tract),"),
            "{text}"
        );
    }

    #[test]
    fn require_passes_exactly_the_features_built_in() {
        for feature in Feature::ALL {
            assert_eq!(require(feature, "x").is_ok(), feature.built_in(), "{feature}");
        }
        let left_out: Vec<Feature> = Feature::left_out().collect();
        assert_eq!(
            left_out.is_empty(),
            cfg!(all(feature = "models", feature = "zenoh"))
        );
    }
}
