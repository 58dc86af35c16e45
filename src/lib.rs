//! `runout`: snow-avalanche run-out mapping from a DEM and path
//! centrelines, after McClung (1990), "A model for scaling avalanche
//! speeds". The science modules (`profile`, `beta`, `parabola`, `runout`,
//! `analysis`) are pure functions on plain data; `input` and `output` do
//! the GDAL work around them; `pipeline` runs the paths in parallel.
//! `shared/MODEL.md` of the project is the specification cited throughout.

// `!(x > 0.0)` is how a check also refuses NaN; matrix code reads best
// with index loops.
#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::needless_range_loop)]

pub mod analysis;
pub mod beta;
pub mod error;
pub mod fit;
pub mod gdal_env;
pub mod grid;
pub mod input;
pub mod job;
pub mod merge;
pub mod output;
pub mod parabola;
pub mod pipeline;
pub mod profile;
pub mod progress;
pub mod qgis_plugin;
pub mod ranges;
pub mod runout;
pub mod shard;
pub mod speed;
pub mod zones;
