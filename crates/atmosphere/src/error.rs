//! Errors of the atmosphere core. Every variant names the input and the reason.

use std::path::PathBuf;

#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A parameter (a TOML key, a resolution, a setting) has an invalid value.
    #[error("{field}: {reason}")]
    InvalidParameter { field: String, reason: String },
    /// A file could not be parsed.
    #[error("{source_name}: {message}")]
    Parse {
        source_name: String,
        message: String,
    },
    /// A file or folder could not be read or written. (The cause is in the
    /// message, not chained as a source, so it is printed once.)
    #[error("{}: {cause}", path.display())]
    Io {
        path: PathBuf,
        cause: std::io::Error,
    },
    /// A table file exists but is not what the manifest says it is.
    #[error("table file {}: {reason}", path.display())]
    TableFile { path: PathBuf, reason: String },
    /// The caller's progress callback asked the precomputation to stop
    /// (`precompute::Progress`).
    #[error("precomputation cancelled")]
    Cancelled,
}

impl Error {
    pub fn invalid(field: impl Into<String>, reason: impl Into<String>) -> Self {
        Error::InvalidParameter {
            field: field.into(),
            reason: reason.into(),
        }
    }

    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Error::Io {
            path: path.into(),
            cause: source,
        }
    }
}

pub type Result<T> = std::result::Result<T, Error>;
