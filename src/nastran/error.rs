//! Reader errors. Every variant names the file and line; card errors also name the card,
//! the field number (QRG numbering: 1 = card name, 2-9 data, 10 continuation) and its QRG
//! name, and quote the raw text.
//!
//! The reader collects up to [`MAX_ERRORS`] errors before it stops and returns them together
//! as [`Errors`].

use std::fmt;
use std::path::PathBuf;

/// Number of errors collected before the reader gives up.
pub const MAX_ERRORS: usize = 100;

/// One reader error.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A field does not hold the expected kind of value.
    #[error("{file}:{line}: {card} field {field} ({name}): expected {expected}, found \"{raw}\"")]
    Field {
        /// File.
        file: PathBuf,
        /// Line of the field.
        line: u32,
        /// Card name.
        card: String,
        /// QRG field number on its line (1-10). For large-field lines it is the small-field
        /// equivalent: 2-5 on the first line of a pair, 6-9 on its `*` continuation.
        field: u8,
        /// QRG field name.
        name: &'static str,
        /// What was expected ("integer", "real (with a decimal point)", ...).
        expected: String,
        /// The field's text (trimmed).
        raw: String,
    },
    /// A card-level problem (inconsistent or unsupported values).
    #[error("{file}:{line}: {card}: {message}")]
    Card {
        /// File.
        file: PathBuf,
        /// Line of the card's first line.
        line: u32,
        /// Card name.
        card: String,
        /// What is wrong.
        message: String,
    },
    /// A second card with an id already used in the same id space.
    #[error("{file}:{line}: {card} {id}: duplicate {space} id (first defined at {first})")]
    Duplicate {
        /// File.
        file: PathBuf,
        /// Line.
        line: u32,
        /// Card name.
        card: String,
        /// The id.
        id: u32,
        /// Id space ("grid", "element", ...).
        space: &'static str,
        /// `file:line` of the first definition.
        first: String,
    },
    /// A malformed line (continuation without a card, bad INCLUDE, too many free fields).
    #[error("{file}:{line}: {message}")]
    Syntax {
        /// File.
        file: PathBuf,
        /// Line.
        line: u32,
        /// What is wrong.
        message: String,
    },
    /// A file could not be read.
    #[error("{}: cannot read: {source}{}", path.display(), included_from.as_ref().map(|s| format!(" (included from {s})")).unwrap_or_default())]
    Io {
        /// The file.
        path: PathBuf,
        /// `file:line` of the INCLUDE, if any.
        included_from: Option<String>,
        /// The I/O error.
        source: std::io::Error,
    },
    /// An INCLUDE cycle.
    #[error("{file}:{line}: INCLUDE cycle: {} is already being read ({chain})", path.display())]
    IncludeCycle {
        /// File of the INCLUDE.
        file: PathBuf,
        /// Line of the INCLUDE.
        line: u32,
        /// The file included again.
        path: PathBuf,
        /// The include chain.
        chain: String,
    },
    /// A structural card the reader does not support.
    #[error("{file}:{line}: {card}: unsupported structural card ({count} in the deck); nrev cannot model it")]
    UnsupportedStructural {
        /// File of the first one.
        file: PathBuf,
        /// Line of the first one.
        line: u32,
        /// Card name.
        card: String,
        /// How many.
        count: usize,
    },
    /// A reference to a missing card, or a cycle, found while resolving.
    #[error("{file}:{line}: {card} {id}: {message}")]
    Reference {
        /// File.
        file: PathBuf,
        /// Line.
        line: u32,
        /// Card name.
        card: String,
        /// Id of the card holding the reference.
        id: u32,
        /// What is wrong.
        message: String,
    },
}

/// Errors returned together ("collect, then fail").
#[derive(Debug)]
pub struct Errors {
    /// The errors, in deck order (at most [`MAX_ERRORS`]).
    pub errors: Vec<Error>,
    /// Whether the reader stopped because it reached [`MAX_ERRORS`].
    pub truncated: bool,
}

impl Errors {
    /// A single error.
    pub fn one(error: Error) -> Errors {
        Errors { errors: vec![error], truncated: false }
    }
}

impl fmt::Display for Errors {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let n = self.errors.len();
        write!(f, "{n} error{} in deck", if n == 1 { "" } else { "s" })?;
        if self.truncated {
            write!(f, " (stopped after {MAX_ERRORS})")?;
        }
        for e in &self.errors {
            write!(f, "\n  {e}")?;
        }
        Ok(())
    }
}

impl std::error::Error for Errors {}

impl From<Error> for Errors {
    fn from(e: Error) -> Errors {
        Errors::one(e)
    }
}
