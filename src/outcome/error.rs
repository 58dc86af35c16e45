//! Why a path, or a scenario of it, has no result. A path's own error
//! stops only that path; a scenario's (`RunoutError`, `SpeedError` of the
//! science) only that scenario. Messages say what is wrong and what to do.

use crate::science::beta::BetaError;
use crate::science::profile::ProfileError;
use thiserror::Error;

/// Why a feature's geometry cannot be a path (or a point).
#[derive(Debug, Clone, PartialEq, Error, serde::Serialize, serde::Deserialize)]
pub enum GeometryError {
    #[error("feature has no geometry")]
    Missing,
    #[error("geometry is empty")]
    Empty,
    #[error("geometry is a {found}, not {want}")]
    WrongType { found: String, want: String },
    #[error("geometry is a {multi} of {parts} parts: give each part its own feature, or merge them into one line")]
    MultiPart { multi: String, parts: usize },
    #[error("line has {vertices} vertices, more than the {max} a path may have: simplify it (ogr2ogr -simplify 0.5)")]
    TooManyVertices { vertices: usize, max: usize },
    #[error("geometry has non-finite coordinates")]
    NonFinite,
    #[error("coordinates ({}, {}) cannot be longitude/latitude, yet the layer says {crs}: assign the layer its true CRS (ogr2ogr -a_srs EPSG:N)", at(*x, 1), at(*y, 1))]
    NotLonLat { x: f64, y: f64, crs: String },
    #[error("vertex ({}, {}) lies outside the area where {crs} is valid (longitude {west:.1} to {east:.1}, latitude {south:.1} to {north:.1}): check the layer's CRS", at(*x, 6), at(*y, 6))]
    OutsideArea { x: f64, y: f64, crs: String, west: f64, east: f64, south: f64, north: f64 },
    #[error("cannot bring the geometry into the DEM's CRS: {0}")]
    Transform(String),
}

/// Why an attribute of a path cannot be used.
#[derive(Debug, Clone, PartialEq, Error, serde::Serialize, serde::Deserialize)]
#[error("attribute {name} = {value} {problem}")]
pub struct AttributeError {
    pub name: String,
    pub value: String,
    pub problem: String,
}

/// Why the beta point drawn for a path (docs/science.md section 1) cannot
/// be used.
#[derive(Debug, Clone, PartialEq, Error, serde::Serialize, serde::Deserialize)]
pub enum BetaLineError {
    #[error(
        "beta line {line} crosses this path {crossings} times, first at ({x:.1}, {y:.1}): draw it across the path once"
    )]
    CrossesTwice { line: String, crossings: usize, x: f64, y: f64 },
    #[error("beta lines {first} and {second} both cross this path: a path has one beta point; remove one")]
    TwoLines { first: String, second: String },
    #[error("both beta line {line} and the attribute beta_x_m give this path's beta point: keep one")]
    LineAndAttribute { line: String },
}

/// Two regions of different ranges that both hold a path's top.
#[derive(Debug, Clone, PartialEq, Error, serde::Serialize, serde::Deserialize)]
#[error("its top lies in polygons {first} (range {first_range}) and {second} (range {second_range}) of the ranges layer: the polygons overlap there; make them meet edge to edge")]
pub struct RangeOverlap {
    pub first: String,
    pub first_range: String,
    pub second: String,
    pub second_range: String,
}

/// Why a path has no result at all.
#[derive(Debug, Clone, PartialEq, Error, serde::Serialize, serde::Deserialize)]
pub enum PathError {
    #[error(transparent)]
    Geometry(#[from] GeometryError),
    #[error(transparent)]
    Attribute(#[from] AttributeError),
    #[error("duplicate path id {id} (feature {first} has it too): give every path its own id")]
    DuplicateId { id: String, first: usize },
    #[error("two split points lie nearest this path, {first} at ({first_x:.1}, {first_y:.1}) and {second} at ({second_x:.1}, {second_y:.1}): a path has one; remove one, or move it next to the path it belongs to")]
    SplitTwice { first: String, first_x: f64, first_y: f64, second: String, second_x: f64, second_y: f64 },
    #[error("line has fewer than two distinct vertices")]
    TooFewVertices,
    #[error("path leaves the DEM at ({}, {}): use a DEM that covers the whole path, or check the path's CRS", at(*x, 1), at(*y, 1))]
    OffDem { x: f64, y: f64 },
    #[error("path is {length_m:.0} m long, which at a {ds} m step makes {points:.0} profile points (at most {max}): check its coordinates and --ds")]
    TooLong { length_m: f64, ds: f64, points: f64, max: usize },
    #[error("path turns back on itself by {angle_deg:.0} degrees at {x_m:.0} m from the top (at most 120 between steps): redraw it down the fall line")]
    TurnsBack { x_m: f64, angle_deg: f64 },
    #[error("path is {length_m:.0} m long but only {straight_m:.0} m from top to end (more than 3 times): its profile distances would be meaningless; redraw it down the fall line")]
    Winding { length_m: f64, straight_m: f64 },
    #[error("cannot read the DEM: {0}")]
    Dem(String),
    /// An end of the line, as drawn, on a hole of the DEM: which end is
    /// the top is not known yet, so no distance from it can be given.
    #[error("DEM has nodata under the path's {end} vertex as drawn, at ({}, {}): fill the DEM's holes or redraw the path", at(*x, 1), at(*y, 1))]
    EndInHole { end: String, x: f64, y: f64 },
    /// `along`: where on the path, in words ("140 m along the path", "the
    /// path's first vertex as drawn").
    #[error("no tile of the DEM {tiles} covers ({}, {}), {along}: a tile is missing there", at(*x, 1), at(*y, 1))]
    MissingTile { tiles: String, x: f64, y: f64, along: String },
    #[error(transparent)]
    Profile(#[from] ProfileError),
    #[error(transparent)]
    Beta(#[from] BetaError),
    #[error(transparent)]
    BetaLine(#[from] BetaLineError),
    #[error("its top ({}, {}) lies in no polygon of the ranges layer {layer}, and the run names no range for such paths: draw a polygon over it, give the path a range attribute, or give --range (or --fit) for the paths outside", at(*x, 1), at(*y, 1))]
    NoRange { x: f64, y: f64, layer: String },
    #[error("its range attribute '{name}' {why}")]
    UnknownRange { name: String, why: String },
    #[error(transparent)]
    TwoRanges(Box<RangeOverlap>),
    #[error("internal error: {0}; please report it with the path's geometry")]
    Internal(String),
}

/// A coordinate for a message: to `digits` decimals where it is of a
/// plausible size, in scientific notation where it would run to hundreds
/// of digits (a vertex of 1e300).
///
/// ```
/// use runout::outcome::error::at;
/// assert_eq!(at(500123.456, 1), "500123.5");
/// assert_eq!(at(1e300, 1), "1e300");
/// ```
pub fn at(v: f64, digits: usize) -> String {
    if v.is_finite() && v.abs() < 1e12 {
        format!("{v:.digits$}")
    } else {
        crate::science::numbers::shown(v)
    }
}

impl From<crate::science::line_checks::LineError> for PathError {
    fn from(e: crate::science::line_checks::LineError) -> PathError {
        use crate::science::line_checks::LineError;
        use crate::science::profile::SampleError;
        match e {
            LineError::OffTerrain { at, x_m } => {
                ProfileError::Sample { error: SampleError::OffTerrain, at, x_m }.into()
            }
            LineError::TooLong { length_m, ds, points, max } => PathError::TooLong { length_m, ds, points, max },
            LineError::Winding { length_m, straight_m } => PathError::Winding { length_m, straight_m },
            LineError::TurnsBack { x_m, angle_deg } => PathError::TurnsBack { x_m, angle_deg },
        }
    }
}
