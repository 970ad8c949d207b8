//! Errors of bench identification, typed so that the command line can tell a bad
//! campaign (exit 2) from a numeric failure on a valid one (exit 1).

use std::path::PathBuf;

/// What went wrong reading or identifying a campaign.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A file cannot be read.
    #[error("{}: {source}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// The I/O error that stopped the read.
        source: std::io::Error,
    },
    /// campaign.toml is not valid TOML or has an unknown or mistyped key.
    #[error("{}:{line}: {message}", path.display())]
    Toml {
        /// The file.
        path: PathBuf,
        /// Line (1-based; 0 when unknown).
        line: usize,
        /// The parser's message.
        message: String,
    },
    /// campaign.toml parses but a value is not acceptable.
    #[error("{}: {message}", path.display())]
    Campaign {
        /// The file.
        path: PathBuf,
        /// Field and reason.
        message: String,
    },
    /// A recording's CSV is malformed (row 0: the whole file).
    #[error("{}{}: {message}", path.display(), if *row > 0 { format!(":{row}") } else { String::new() })]
    Recording {
        /// The file.
        path: PathBuf,
        /// Row (1-based; 0 for the whole file).
        row: usize,
        /// Column and reason.
        message: String,
    },
    /// The recordings are well formed but cannot support the analysis asked of them
    /// (too few usable samples, a configuration without fitting recordings, a motion
    /// that does not separate inertia from friction).
    #[error("{0}")]
    Unsuitable(String),
    /// A numeric step failed on valid input (a fit that cannot be evaluated or does not
    /// converge): a solver problem, not the user's.
    #[error("{0}")]
    Numeric(String),
}

impl Error {
    /// Whether the error lies in the input (the campaign) rather than in the computation.
    pub fn is_bad_input(&self) -> bool {
        !matches!(self, Error::Numeric(_))
    }
}

/// Result of identification.
pub type Result<T> = std::result::Result<T, Error>;
