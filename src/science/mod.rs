//! The model, as pure functions on plain data: no files, no GDAL. Each
//! module is one step of `docs/science.md`.

pub mod analysis;
pub mod beta;
pub mod calibration;
pub mod grid;
pub mod line_checks;
pub mod numbers;
pub mod parabola;
pub mod profile;
pub mod ranges;
pub mod runout;
pub mod speed;
pub mod zones;
