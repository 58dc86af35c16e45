//! `runout`: snow-avalanche run-out mapping from a DEM and path
//! centrelines, after McClung (1990), "A model for scaling avalanche
//! speeds". The library has three layers, each using only those below it:
//!
//! - [`science`]: the model as pure functions on plain data (profiles,
//!   beta points, run-out models, speeds, zones); no files, no GDAL.
//!   [`outcome`] holds the typed result of one path, for the layers above.
//! - [`io`]: reading the inputs and writing the outputs through GDAL,
//!   each side with its own option types.
//! - [`app`]: the commands: settings and their checks, the parallel engine,
//!   `run`, `fit`, `merge`, progress and the output folder's guarantees.
//!
//! `docs/science.md` explains the model and cites the paper; the code cites
//! its sections.

// `!(x > 0.0)` is how a check also refuses NaN; matrix code reads best
// with index loops.
#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::needless_range_loop)]

pub mod app;

pub mod io;
pub mod outcome;

pub mod science;
