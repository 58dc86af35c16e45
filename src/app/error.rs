//! The errors that stop a whole command (exit 1), by the stage that
//! failed. A path's own error is in its outcome (`crate::outcome`) and stops
//! only that path.

use crate::io::input::InputError;
use crate::io::output::error::OutputError;
use crate::io::output::folder::FolderError;
use thiserror::Error;

/// An error that stops the whole command.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum FatalError {
    /// A flag or job key without physical or practical sense.
    #[error("{0}")]
    Settings(String),
    /// An input that cannot be used at all.
    #[error(transparent)]
    Input(#[from] InputError),
    /// The shards given to `runout merge` are not the whole of one run.
    #[error("{0}")]
    Shard(String),
    /// The observed run-outs give no usable range (`runout fit`).
    #[error("{0}")]
    Fit(String),
    /// The outputs cannot be written.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// The dist folder or the plugin's zip cannot be made.
    #[error("{0}")]
    Package(String),
    /// The atlas cannot be exported to PDF (`runout atlas`).
    #[error("{0}")]
    Atlas(String),
    /// The output folder cannot be taken (locked, not runout's, interrupted).
    #[error(transparent)]
    Folder(#[from] FolderError),
}

impl From<crate::io::crs::CrsError> for FatalError {
    fn from(e: crate::io::crs::CrsError) -> Self {
        FatalError::Input(e.into())
    }
}

impl From<crate::io::shard_file::ShardError> for FatalError {
    fn from(e: crate::io::shard_file::ShardError) -> Self {
        FatalError::Shard(e.to_string())
    }
}

impl From<crate::io::qgis_process::AtlasError> for FatalError {
    fn from(e: crate::io::qgis_process::AtlasError) -> Self {
        FatalError::Atlas(e.to_string())
    }
}

/// A setting that cannot be used.
pub fn fatal(msg: impl Into<String>) -> FatalError {
    FatalError::Settings(msg.into())
}
