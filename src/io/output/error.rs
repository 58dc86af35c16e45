//! Why an output cannot be written: the file and the reason in words.

use std::path::PathBuf;
use thiserror::Error;

/// An output file or folder of the run that cannot be written.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum OutputError {
    /// A file cannot be written: the disk is full, permission denied, ...
    #[error("cannot write {}: {problem}", path.display())]
    Write { path: PathBuf, problem: String },
    /// A folder cannot be made.
    #[error("cannot create {}: {problem}", path.display())]
    Create { path: PathBuf, problem: String },
}

impl OutputError {
    /// `path` cannot be written, for `problem`.
    pub fn write(path: impl Into<PathBuf>, problem: impl Into<String>) -> OutputError {
        OutputError::Write { path: path.into(), problem: problem.into() }
    }
}
