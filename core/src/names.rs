//! Enums whose names are written once. A wire, file or command-line word was written twice before
//! (a serde rename rule and a hand-written `name()` table, sometimes a third time in a `FromStr` or a
//! command-line mirror); [`named_enum!`](crate::named_enum) takes each variant's word once and derives
//! all of them: the serde name, `name()`, `ALL` and `FromStr`.

use std::fmt;

/// A word that names none of an enum's variants.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct UnknownName {
    /// What was being named (`"target"`, `"scenario"`, ...).
    pub what: &'static str,
    /// The word given (at most 40 characters of it).
    pub got: String,
    /// Every accepted word.
    pub expected: &'static [&'static str],
}

impl fmt::Display for UnknownName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "unknown {} {:?} (one of {})",
            self.what,
            self.got,
            self.expected.join(", ")
        )
    }
}

impl std::error::Error for UnknownName {}

/// A fieldless enum with each variant's word given once:
///
/// ```
/// cobotsense_core::named_enum! {
///     /// How a thing is wired.
///     #[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
///     pub enum Wiring("wiring") {
///         /// Each on its own.
///         Apart = "apart",
///         Joined = "joined",
///     }
/// }
/// assert_eq!(Wiring::Joined.name(), "joined");
/// assert_eq!("apart".parse::<Wiring>(), Ok(Wiring::Apart));
/// assert_eq!(serde_json::to_string(&Wiring::Apart).unwrap(), "\"apart\"");
/// assert_eq!(Wiring::ALL, [Wiring::Apart, Wiring::Joined]);
/// ```
///
/// The enum must derive serde's traits (the words become `#[serde(rename)]`); the string in
/// parentheses names the kind of thing in parse errors.
#[macro_export]
macro_rules! named_enum {
    (
        $(#[$meta:meta])*
        $vis:vis enum $name:ident($what:literal) {
            $( $(#[$variant_meta:meta])* $variant:ident = $word:literal ),+ $(,)?
        }
    ) => {
        $(#[$meta])*
        $vis enum $name {
            $( $(#[$variant_meta])* #[serde(rename = $word)] $variant ),+
        }

        impl $name {
            /// Every variant, in declaration order.
            pub const ALL: [$name; [$($word),+].len()] = [$($name::$variant),+];
            /// Every variant's word, in declaration order.
            pub(crate) const NAMES: [&'static str; [$($word),+].len()] = [$($word),+];

            /// Its word (on the wire, in files and on the command line).
            pub fn name(self) -> &'static str {
                match self {
                    $($name::$variant => $word),+
                }
            }
        }

        impl ::std::str::FromStr for $name {
            type Err = $crate::names::UnknownName;

            fn from_str(text: &str) -> Result<Self, Self::Err> {
                Self::ALL
                    .into_iter()
                    .find(|variant| variant.name() == text)
                    .ok_or_else(|| $crate::names::UnknownName {
                        what: $what,
                        got: text.chars().take(40).collect(),
                        expected: &Self::NAMES,
                    })
            }
        }
    };
}
