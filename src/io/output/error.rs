//! Why an output cannot be written: the file and the reason in words.

use std::path::PathBuf;
use thiserror::Error;

/// An output file or folder of the run that cannot be written.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum OutputError {
    /// A file cannot be written: the disk is full, permission denied, ...
    #[error("cannot write {}: {problem}", path.display())]
    Write { path: PathBuf, problem: WriteError },
    /// A folder cannot be made.
    #[error("cannot create {}: {problem}", path.display())]
    Create { path: PathBuf, problem: WriteError },
}

impl OutputError {
    /// `path` cannot be written, for `problem`.
    pub fn write(path: impl Into<PathBuf>, problem: WriteError) -> OutputError {
        OutputError::Write { path: path.into(), problem }
    }
}

/// Why a file could not be written, without its name (the caller adds it,
/// in `OutputError`).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum WriteError {
    /// The file system said no, in words: the disk is full, permission
    /// denied, a name too long.
    #[error("{0}")]
    Disk(String),
    /// GDAL said no, in its own words.
    #[error("{0}")]
    Gdal(String),
    /// The contents could not be made (a plot rendered, a record encoded).
    #[error("{0}")]
    Content(String),
}

impl From<std::io::Error> for WriteError {
    fn from(e: std::io::Error) -> WriteError {
        WriteError::Disk(crate::io::words::io_words(&e))
    }
}
