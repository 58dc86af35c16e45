//! The integration tests, gathered into one test binary of modules (as
//! ripgrep's are), so that one link serves them all: in the bundled and
//! Windows builds each test binary links GDAL and PROJ statically.
//!
//! Run one module's tests with a filter: `cargo test --test integration
//! shards::`. Each module says what it covers; `common` holds their
//! helpers (the runout binary's runs, fixtures, QGIS's Python).

mod analytic;
mod architecture;
mod avaframe_reference;
mod bad_input;
mod beta_lines;
mod bundled;
mod catalogue;
mod common;
mod dem_types;
mod fit;
mod outputs;
mod plot_labels;
mod progress_json;
mod property;
mod qgis_client;
mod qgis_plugin;
mod ranges;
mod remote_dem;
mod scenario_colours;
mod shards;
mod speed_model;
mod speed_outputs;
mod styles;
mod tiled_dem;
mod windows;
