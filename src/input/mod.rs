//! Reading the inputs through GDAL: the terrain model, the path lines and
//! the split points, all brought into the DEM's CRS.

pub mod crs;
pub mod dem;
pub mod paths;
pub mod split;

/// An error that stops the whole run (an unreadable DEM, a bad layer).
#[derive(Debug, Clone, PartialEq)]
pub struct FatalError(pub String);

impl std::fmt::Display for FatalError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for FatalError {}

pub fn fatal(msg: impl Into<String>) -> FatalError {
    FatalError(msg.into())
}
