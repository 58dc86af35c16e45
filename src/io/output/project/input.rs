//! What the project is made from, and the facts of it that the layer tree,
//! the layers and the layout all read.

use crate::io::output::layer::Layer;
use crate::io::output::options::OutputOptions;
use crate::io::output::style::xml;
use crate::science::analysis::ZoneConfig;

/// What the project's pages say of the run beside its layers.
#[derive(Debug, Clone, Default)]
pub struct RunFacts {
    /// The DEM as given.
    pub dem: String,
    /// Its cell size (m) and CRS in words.
    pub dem_cell_m: f64,
    pub dem_crs: String,
    /// Its elevations' range (m), from GDAL's statistics: the colours'.
    pub elevation: Option<(f64, f64)>,
    /// When the run was made (ISO 8601, UTC): a project variable, the one
    /// line of runout.qgs that differs between two runs of the same inputs.
    pub time_utc: String,
}

/// What the project shows: the run folder's layers that were written, the
/// DEM and its CRS.
pub struct ProjectInput<'a> {
    /// The DEM as the project should find it (relative to the run folder
    /// where it can be).
    pub dem_source: String,
    pub crs_wkt: &'a str,
    /// Layers of runout.gpkg that exist in this run, by name.
    pub layers: &'a [Layer],
    pub opts: &'a OutputOptions,
    pub zones: &'a ZoneConfig,
    /// The run's title: the job's name or the model.
    pub title: &'a str,
    pub facts: &'a RunFacts,
}

/// A layer's id in the project: QGIS gives a new id to a layer whose id is
/// a bare word, so ids carry a prefix.
pub fn id(name: &str) -> String {
    format!("runout_{name}")
}

/// Is `layer` shown when the project opens: the envelope's lines only
/// where it has no polygons.
pub fn shown(layer: Layer, input: &ProjectInput) -> bool {
    let polygons = input.layers.contains(&Layer::PressureEnvelopePolygons);
    match layer {
        Layer::PressureEnvelope => !polygons,
        _ => layer.shown(),
    }
}

/// A CRS as QGIS writes it, by its WKT.
pub fn spatialrefsys(wkt: &str) -> String {
    format!("<spatialrefsys nativeFormat=\"Wkt\"><wkt>{}</wkt></spatialrefsys>", xml(wkt))
}

/// A layer's CRS element.
pub fn srs(wkt: &str) -> String {
    format!("<srs>{}</srs>", spatialrefsys(wkt))
}
