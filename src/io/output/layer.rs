//! The map layers a run can write, each fact of a layer in one place: its
//! name (the GeoPackage table and file name), its title in QGIS, its
//! geometry, its group and place in the layer tree, and its style. The
//! writers, the styles, the project and the QGIS plugin (through
//! `runout layers --json`) all read them from here.

use serde::Serialize;

/// A layer of the run's map, in the project's layer tree order, top
/// (drawn last) to bottom.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Layer {
    RunoutLines,
    RunoutPoints,
    /// The stretch of each path between the run-out at the two ends of
    /// x_p's 95 % interval (a bootstrapped fit, `runout run --fit`).
    RunoutBand,
    BetaPoints,
    /// The straight continuation of a path past its drawn end
    /// (`--extend-runout`): terrain nobody drew, drawn dashed.
    PathExtensions,
    Paths,
    /// The inputs an expert drew: split points, beta lines (each where
    /// given) and the range regions of --ranges.
    SplitPoints,
    BetaLines,
    RangeRegions,
    PressureEnvelopePolygons,
    SpeedEnvelopePolygons,
    PressureEnvelope,
    SpeedEnvelope,
    PressureZonePolygons,
    SpeedZonePolygons,
    PressureZones,
    SpeedZones,
    /// The terrain's contour lines at each atlas page's interval.
    Contours,
    Hillshade,
    Elevation,
    /// The scenarios of every path, failed ones too (runout.csv as a
    /// table): the atlas page's table.
    Runout,
    /// The atlas's pages: an overview of every path, then one page per
    /// path, each a rectangle framing every feature of its path.
    Pages,
}

/// What a layer's features are.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Geometry {
    Point,
    Line,
    Polygon,
    /// A table without geometry.
    None,
    /// Drawn from the DEM.
    Raster,
}

/// How a layer is drawn (`style::style` builds the QGIS style).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Styling {
    /// One colour per scenario.
    Scenario,
    /// One colour per speed or pressure class.
    Class,
    /// One colour per class, the map scenario's shown.
    ScenarioAndClass,
    /// Path lines, labelled.
    Path,
    /// A path's extension past its drawn end: dashed, labelled as such.
    Extension,
    /// What the expert gave: split points, beta lines, range regions.
    Given,
    /// Beta points, labelled with the path's name.
    BetaPoint,
    /// Contour lines, index contours heavier and labelled, those of the
    /// atlas page's interval shown.
    Contours,
    /// The DEM's hillshade, multiplied over the elevation.
    Hillshade,
    /// The DEM's grey stretch.
    Elevation,
    /// Not drawn.
    None,
}

/// Whether a zone layer is of speed or of pressure.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    Speed,
    Pressure,
}

impl Layer {
    /// Every layer, in the layer tree's order.
    pub const ALL: [Layer; 22] = [
        Layer::RunoutLines,
        Layer::RunoutPoints,
        Layer::RunoutBand,
        Layer::BetaPoints,
        Layer::PathExtensions,
        Layer::Paths,
        Layer::SplitPoints,
        Layer::BetaLines,
        Layer::RangeRegions,
        Layer::PressureEnvelopePolygons,
        Layer::SpeedEnvelopePolygons,
        Layer::PressureEnvelope,
        Layer::SpeedEnvelope,
        Layer::PressureZonePolygons,
        Layer::SpeedZonePolygons,
        Layer::PressureZones,
        Layer::SpeedZones,
        Layer::Contours,
        Layer::Hillshade,
        Layer::Elevation,
        Layer::Runout,
        Layer::Pages,
    ];

    /// The table's name in runout.gpkg, and NAME.geojson beside it.
    pub fn name(self) -> &'static str {
        match self {
            Layer::RunoutLines => "runout_lines",
            Layer::RunoutPoints => "runout_points",
            Layer::RunoutBand => "runout_band",
            Layer::BetaPoints => "beta_points",
            Layer::PathExtensions => "path_extensions",
            Layer::Paths => "paths",
            Layer::SplitPoints => "split_points",
            Layer::BetaLines => "beta_lines",
            Layer::RangeRegions => "range_regions",
            Layer::PressureEnvelopePolygons => "pressure_envelope_polygons",
            Layer::SpeedEnvelopePolygons => "speed_envelope_polygons",
            Layer::PressureEnvelope => "pressure_envelope",
            Layer::SpeedEnvelope => "speed_envelope",
            Layer::PressureZonePolygons => "pressure_zone_polygons",
            Layer::SpeedZonePolygons => "speed_zone_polygons",
            Layer::PressureZones => "pressure_zones",
            Layer::SpeedZones => "speed_zones",
            Layer::Contours => "contours",
            Layer::Hillshade => "hillshade",
            Layer::Elevation => "elevation",
            Layer::Runout => "runout",
            Layer::Pages => "atlas_pages",
        }
    }

    /// Its name in QGIS's layer tree.
    pub fn title(self) -> &'static str {
        match self {
            Layer::RunoutLines => "run-out lines",
            Layer::RunoutPoints => "run-out points",
            Layer::RunoutBand => "run-out, 95 % interval",
            Layer::BetaPoints => "beta points",
            Layer::PathExtensions => "extensions (not drawn)",
            Layer::SplitPoints => "split points (given)",
            Layer::BetaLines => "beta lines (given)",
            Layer::RangeRegions => "range regions (given)",
            Layer::Paths => "paths",
            Layer::PressureEnvelopePolygons => "pressure classes (envelope)",
            Layer::SpeedEnvelopePolygons => "speed classes (envelope)",
            Layer::PressureEnvelope => "pressure classes along the path (envelope)",
            Layer::SpeedEnvelope => "speed classes along the path (envelope)",
            Layer::PressureZonePolygons => "pressure classes per scenario",
            Layer::SpeedZonePolygons => "speed classes per scenario",
            Layer::PressureZones => "pressure classes per scenario along the path",
            Layer::SpeedZones => "speed classes per scenario along the path",
            Layer::Contours => "contours",
            Layer::Hillshade => "hillshade",
            Layer::Elevation => "DEM",
            Layer::Runout => "scenarios (table)",
            Layer::Pages => "atlas pages",
        }
    }

    /// The group of the layer tree it sits in.
    pub fn group(self) -> &'static str {
        match self {
            Layer::RunoutLines | Layer::RunoutPoints | Layer::RunoutBand => "Run-out",
            Layer::BetaPoints | Layer::PathExtensions | Layer::Paths => "Paths",
            Layer::SplitPoints | Layer::BetaLines | Layer::RangeRegions => "Inputs given",
            Layer::PressureEnvelopePolygons
            | Layer::SpeedEnvelopePolygons
            | Layer::PressureEnvelope
            | Layer::SpeedEnvelope => "Envelope of the scenarios",
            Layer::PressureZonePolygons | Layer::SpeedZonePolygons | Layer::PressureZones | Layer::SpeedZones => {
                ZONES_GROUP
            }
            Layer::Contours | Layer::Hillshade | Layer::Elevation => "Terrain",
            Layer::Runout | Layer::Pages => "Tables",
        }
    }

    pub fn geometry(self) -> Geometry {
        match self {
            Layer::RunoutPoints | Layer::BetaPoints | Layer::SplitPoints => Geometry::Point,
            Layer::RunoutLines
            | Layer::RunoutBand
            | Layer::PathExtensions
            | Layer::Paths
            | Layer::BetaLines
            | Layer::Contours
            | Layer::PressureEnvelope
            | Layer::SpeedEnvelope
            | Layer::PressureZones
            | Layer::SpeedZones => Geometry::Line,
            Layer::PressureEnvelopePolygons
            | Layer::SpeedEnvelopePolygons
            | Layer::PressureZonePolygons
            | Layer::SpeedZonePolygons
            | Layer::RangeRegions
            | Layer::Pages => Geometry::Polygon,
            Layer::Hillshade | Layer::Elevation => Geometry::Raster,
            Layer::Runout => Geometry::None,
        }
    }

    pub fn styling(self) -> Styling {
        match self {
            Layer::RunoutLines | Layer::RunoutPoints | Layer::RunoutBand => Styling::Scenario,
            Layer::BetaPoints => Styling::BetaPoint,
            Layer::Paths => Styling::Path,
            Layer::PathExtensions => Styling::Extension,
            Layer::SplitPoints | Layer::BetaLines | Layer::RangeRegions => Styling::Given,
            Layer::PressureEnvelopePolygons
            | Layer::SpeedEnvelopePolygons
            | Layer::PressureEnvelope
            | Layer::SpeedEnvelope => Styling::Class,
            Layer::PressureZonePolygons | Layer::SpeedZonePolygons | Layer::PressureZones | Layer::SpeedZones => {
                Styling::ScenarioAndClass
            }
            Layer::Contours => Styling::Contours,
            Layer::Hillshade => Styling::Hillshade,
            Layer::Elevation => Styling::Elevation,
            Layer::Runout | Layer::Pages => Styling::None,
        }
    }

    /// Shown when the project opens (the envelope's lines only where the
    /// run has no envelope polygons: `project` decides that one).
    pub fn shown(self) -> bool {
        matches!(
            self,
            Layer::RunoutLines
                | Layer::RunoutBand
                | Layer::BetaPoints
                | Layer::PathExtensions
                | Layer::Paths
                | Layer::SplitPoints
                | Layer::BetaLines
                | Layer::RangeRegions
                | Layer::PressureEnvelopePolygons
                | Layer::PressureEnvelope
                | Layer::Contours
                | Layer::Hillshade
                | Layer::Elevation
                | Layer::Runout
        )
    }

    /// Speed or pressure, for the zone and envelope layers.
    /// The layer's opacity in the project: the class and envelope
    /// polygons let the terrain show through; every other layer is opaque.
    pub fn opacity(self) -> f64 {
        match self {
            Layer::PressureEnvelopePolygons
            | Layer::SpeedEnvelopePolygons
            | Layer::PressureZonePolygons
            | Layer::SpeedZonePolygons => 0.7,
            _ => 1.0,
        }
    }

    pub fn quantity(self) -> Option<Quantity> {
        match self {
            Layer::SpeedEnvelopePolygons | Layer::SpeedEnvelope | Layer::SpeedZonePolygons | Layer::SpeedZones => {
                Some(Quantity::Speed)
            }
            Layer::PressureEnvelopePolygons
            | Layer::PressureEnvelope
            | Layer::PressureZonePolygons
            | Layer::PressureZones => Some(Quantity::Pressure),
            _ => None,
        }
    }

    /// Drawn from the DEM rather than read from runout.gpkg.
    pub fn from_dem(self) -> bool {
        self.geometry() == Geometry::Raster
    }
}

/// The group of the per-scenario zones, hidden when the project opens.
pub const ZONES_GROUP: &str = "Zones per scenario";

/// One layer as `runout layers --json` prints it.
#[derive(Debug, Serialize)]
pub struct LayerInfo {
    pub name: &'static str,
    pub title: &'static str,
    pub group: &'static str,
    pub geometry: Geometry,
    pub style: Styling,
    pub shown: bool,
    /// "gpkg" (a table of runout.gpkg) or "dem" (drawn from the DEM).
    pub source: &'static str,
}

impl From<Layer> for LayerInfo {
    fn from(l: Layer) -> LayerInfo {
        LayerInfo {
            name: l.name(),
            title: l.title(),
            group: l.group(),
            geometry: l.geometry(),
            style: l.styling(),
            shown: l.shown(),
            source: if l.from_dem() { "dem" } else { "gpkg" },
        }
    }
}

/// Every layer, in tree order, as JSON.
pub fn describe_json() -> String {
    let all: Vec<LayerInfo> = Layer::ALL.into_iter().map(LayerInfo::from).collect();
    serde_json::to_string_pretty(&all).expect("layers serialise")
}

/// Every layer, in tree order, as a table in words.
pub fn describe() -> String {
    let mut out = String::from("name                        geometry  group               title\n");
    for l in Layer::ALL {
        let geometry = format!("{:?}", l.geometry()).to_lowercase();
        out.push_str(&format!("{:<28}{:<10}{:<20}{}\n", l.name(), geometry, l.group(), l.title()));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_layer_has_its_own_name() {
        let mut names: Vec<&str> = Layer::ALL.iter().map(|l| l.name()).collect();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), Layer::ALL.len());
    }

    #[test]
    fn the_polygon_layers_are_the_ones_named_so() {
        for l in Layer::ALL {
            let zones = l.geometry() == Geometry::Polygon && l != Layer::Pages && l != Layer::RangeRegions;
            assert_eq!(zones, l.name().ends_with("polygons"), "{l:?}");
            assert_eq!(zones, l.opacity() < 1.0, "{l:?}: the class polygons alone let the terrain through");
            assert_eq!(l.quantity() == Some(Quantity::Speed), l.name().starts_with("speed"), "{l:?}");
        }
    }
}
