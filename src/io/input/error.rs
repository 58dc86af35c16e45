//! Why an input cannot be used at all: the run stops before anything is
//! written (exit 1), naming the input, its path and what to do.

use thiserror::Error;

/// Which input a message is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Input {
    Dem,
    Paths,
    SplitPoints,
    BetaLines,
    Ranges,
    Runouts,
    FitFile,
    JobFile,
}

impl std::fmt::Display for Input {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Input::Dem => "DEM",
            Input::Paths => "paths layer",
            Input::SplitPoints => "split-point layer",
            Input::BetaLines => "beta-line layer",
            Input::Ranges => "ranges layer",
            Input::Runouts => "run-out layer",
            Input::FitFile => "fit file",
            Input::JobFile => "job file",
        })
    }
}

/// An input that cannot be used.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum InputError {
    /// The file or layer itself: missing, unreadable, of the wrong kind.
    #[error("{input} {path}: {problem}")]
    Unusable { input: Input, path: String, problem: String },
    /// A CRS given or found that cannot be used.
    #[error(transparent)]
    Crs(#[from] crate::io::crs::CrsError),
}

/// An input that cannot be used.
pub fn bad_input(input: Input, path: &str, problem: impl Into<String>) -> InputError {
    InputError::Unusable { input, path: path.to_string(), problem: problem.into() }
}
