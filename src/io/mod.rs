//! Reading the inputs ([`input`]) and writing the outputs ([`output`])
//! through GDAL, with what both sides share: the CRS helpers and GDAL's
//! environment; and the system's thread clock ([`clock`]) for the timings.

pub mod clock;
pub mod crs;
pub mod fit_file;
pub mod gdal_env;
pub mod input;
pub mod output;
pub mod qgis_process;
pub mod shard_file;
pub mod words;
