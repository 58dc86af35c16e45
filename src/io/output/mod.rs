//! Writers for the run's outputs: the tables and their files (CSV,
//! GeoPackage, GeoJSON, FlatGeobuf), plots, the report, QGIS styles and
//! project, and the output folder that holds one whole run.

pub mod band;
pub mod contours;
pub mod csv;
pub mod drawn;
pub mod error;
pub mod fit_outputs;
pub mod folder;
pub mod geojson;
pub mod gpkg;
pub mod gumbel_plot;
pub mod layer;
pub mod layers;
pub mod options;
pub mod pages;
pub mod palette;
pub mod plugin_zip;
pub mod png;
pub mod profile_plot;
pub mod project;
pub mod report;
pub mod run_writer;
pub mod style;
pub mod svg;
pub mod table;
pub mod whole;
