//! Errors of the campaign reader and writer. Every error names where the problem is: the file,
//! and the line and column of a CSV or the key of campaign.toml, as campaign/1 requires.

use std::path::PathBuf;

/// Why a campaign was rejected (reading) or not written (writing).
#[derive(Debug, thiserror::Error)]
pub enum CampaignError {
    /// A file could not be read or written.
    #[error("{}: {what}: {source}", file.display())]
    Io {
        /// The file or folder.
        file: PathBuf,
        /// What was being done (`cannot read`, `cannot write`, ...).
        what: String,
        /// The operating system's error.
        source: std::io::Error,
    },
    /// campaign.toml is not valid TOML (the parser's message names line and column).
    #[error("{}: TOML syntax error: {message}", file.display())]
    TomlSyntax {
        /// campaign.toml.
        file: PathBuf,
        /// The parser's message, with line and column.
        message: String,
    },
    /// A key of campaign.toml is missing or has a bad value. `key` is the full dotted path,
    /// e.g. `runs[3].kind` (index from 0, in file order), with the run id when known.
    #[error("{}: key `{key}`: {message}", file.display())]
    Key {
        /// campaign.toml.
        file: PathBuf,
        /// Dotted key path (`format`, `runs[2].airspeed_m_s`, ...).
        key: String,
        /// What is wrong.
        message: String,
    },
    /// A CSV problem at one field: `line` is the 1-based line of the file, `column` the
    /// header name of the column (`column_index` 1-based).
    #[error("{}:{line}: column `{column}` (field {column_index}): {message}", file.display())]
    Field {
        /// The CSV file.
        file: PathBuf,
        /// 1-based line number in the file.
        line: usize,
        /// Column name from the header.
        column: String,
        /// 1-based position of the field in the row.
        column_index: usize,
        /// What is wrong.
        message: String,
    },
    /// A CSV row with another number of fields than the header.
    #[error("{}:{line}: row has {found} fields, the header has {expected}", file.display())]
    FieldCount {
        /// The CSV file.
        file: PathBuf,
        /// 1-based line number where the row starts.
        line: usize,
        /// Fields in the row.
        found: usize,
        /// Fields in the header.
        expected: usize,
    },
    /// A CSV problem of a whole line (missing header, missing column, malformed header).
    #[error("{}:{line}: {message}", file.display())]
    Line {
        /// The CSV file.
        file: PathBuf,
        /// 1-based line number (the header line for a missing column).
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// The campaign cannot be written (invalid in-memory content, target not empty, ...).
    #[error("{}: {message}", file.display())]
    Write {
        /// The target.
        file: PathBuf,
        /// What is wrong.
        message: String,
    },
}

impl CampaignError {
    /// The file the error is about.
    pub fn file(&self) -> &std::path::Path {
        match self {
            CampaignError::Io { file, .. }
            | CampaignError::TomlSyntax { file, .. }
            | CampaignError::Key { file, .. }
            | CampaignError::Field { file, .. }
            | CampaignError::FieldCount { file, .. }
            | CampaignError::Line { file, .. }
            | CampaignError::Write { file, .. } => file,
        }
    }
}
