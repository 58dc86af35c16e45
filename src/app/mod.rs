//! The commands: settings and their checks, the engine that runs the paths
//! in parallel, `run`, `fit` and `merge`, progress, and the QGIS plugin.

pub mod atlas;
pub mod checks;
pub mod commands;
pub mod defaults;
pub mod engine;
pub mod error;
pub mod exit;
pub mod fit;
pub mod inputs;
pub mod job;
pub mod merge;
pub mod plugin_metadata;
pub mod progress;
pub mod qgis_plugin;
pub mod ranges;
pub mod ranges_listing;
pub mod run;
pub mod run_output;
pub mod session;
pub mod settings;
pub mod terrain;
