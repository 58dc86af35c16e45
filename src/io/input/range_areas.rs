//! Regions of a regional run (docs/guide.md, "A range per region"):
//! polygons whose `range` attribute names the run-out range of the paths
//! whose top lies inside, found through an R-tree over their boxes.

use crate::io::crs;
use crate::io::input::paths::open_vector;
use crate::io::input::{bad_input, Input, InputError};
use gdal::spatial_ref::SpatialRef;
use gdal::vector::{Geometry, LayerAccess};
use geo::{Contains, Coord, LineString, MultiPolygon, Polygon};
use rstar::primitives::{GeomWithData, Rectangle};
use rstar::RTree;

/// Most vertices the polygons of a ranges layer may have together: a
/// bound on what the layer can make the run hold (about 100 MB).
pub const MAX_VERTICES: usize = 1_000_000;
/// Most vertices one polygon may have, as one path may.
pub const MAX_POLYGON_VERTICES: usize = 100_000;

/// One polygon of the layer, in the DEM's CRS.
#[derive(Debug, Clone)]
pub struct RangeArea {
    /// The feature's `id` attribute, else its feature id.
    pub id: String,
    /// Its `range` attribute, as given.
    pub range: String,
    pub shape: MultiPolygon<f64>,
}

/// The polygons, and the R-tree over their boxes.
pub struct RangeAreas {
    /// The layer's file, for messages and for fit files named relative to it.
    pub source: String,
    pub areas: Vec<RangeArea>,
    tree: RTree<GeomWithData<Rectangle<[f64; 2]>, usize>>,
}

impl RangeAreas {
    pub fn new(source: &str, areas: Vec<RangeArea>) -> RangeAreas {
        use geo::BoundingRect;
        let boxes = areas
            .iter()
            .enumerate()
            .filter_map(|(i, a)| a.shape.bounding_rect().map(|r| (i, r)))
            .map(|(i, r)| GeomWithData::new(Rectangle::from_corners([r.min().x, r.min().y], [r.max().x, r.max().y]), i))
            .collect();
        RangeAreas { source: source.to_string(), areas, tree: RTree::bulk_load(boxes) }
    }

    /// The polygons that hold `at` inside, in layer order; where none
    /// does, the first whose boundary it lies on (a point on the border of
    /// two regions takes one of them, not both).
    pub fn holding(&self, at: Coord<f64>) -> Vec<&RangeArea> {
        let mut near: Vec<usize> = self.tree.locate_all_at_point([at.x, at.y]).map(|g| g.data).collect();
        near.sort_unstable();
        let inside: Vec<&RangeArea> = near.iter().map(|&i| &self.areas[i]).filter(|a| a.shape.contains(&at)).collect();
        if !inside.is_empty() {
            return inside;
        }
        near.iter().map(|&i| &self.areas[i]).find(|a| geo::Intersects::intersects(&a.shape, &at)).into_iter().collect()
    }
}

/// Reads the polygons of a ranges layer into the DEM's CRS. A feature that
/// is no polygon, or has no `range`, stops the run: the layer is at fault.
pub fn read(source: &str, layer: Option<&str>, dem_srs: &SpatialRef) -> Result<RangeAreas, InputError> {
    let bad = |problem: String| bad_input(Input::Ranges, source, problem);
    let ds = open_vector(Input::Ranges, source)?;
    let names: Vec<String> = ds.layers().map(|l| l.name()).collect();
    let mut lyr = match layer {
        Some(want) => ds
            .layer_by_name(want)
            .map_err(|_| bad(format!("has no layer '{want}'; its layers are {}", names.join(", "))))?,
        None => ds.layer(0).map_err(|e| bad(format!("holds no layer to read: {e}")))?,
    };
    let from = lyr.spatial_ref().map(crs::traditional).ok_or_else(|| {
        bad("has no CRS: assign it the CRS its polygons are drawn in (ogr2ogr -a_srs EPSG:N), so that they are brought into the DEM's".into())
    })?;
    let to_dem = crs::transform(&from, dem_srs)?;
    // Each vertex where the layer's CRS is valid, and, brought into the
    // DEM's CRS, where that one is: a polygon of 1e308 or a rectangle
    // round the world would contain nothing it seems to.
    let areas_of_use = (crs::Area::of(&from), crs::Area::of(dem_srs), crs::describe(&from), crs::describe(dem_srs));
    let fields: Vec<String> = lyr.defn().fields().map(|f| f.name()).collect();
    let field = |want: &str| fields.iter().position(|n| n.eq_ignore_ascii_case(want));
    let range_idx = field("range").ok_or_else(|| {
        bad(format!(
            "has no field 'range' naming each polygon's range; its fields are {}",
            if fields.is_empty() { "none".to_string() } else { fields.join(", ") }
        ))
    })?;
    let id_idx = field("id");
    let mut areas = Vec::new();
    let mut vertices = 0;
    for (index, feature) in lyr.features().enumerate() {
        let fid = feature.fid().unwrap_or(index as u64);
        let id = id_idx
            .and_then(|i| feature.field_as_string(i).ok().flatten())
            .map(|s| s.trim().to_string())
            .filter(|s| !s.is_empty())
            .unwrap_or_else(|| fid.to_string());
        let range = feature
            .field_as_string(range_idx)
            .ok()
            .flatten()
            .map(|s| s.trim().to_string())
            .filter(|s| !s.is_empty())
            .ok_or_else(|| {
                bad(format!("polygon {id} has no range: give its 'range' a preset (runout ranges) or a fit.json"))
            })?;
        let geom = feature
            .geometry()
            .ok_or_else(|| bad(format!("polygon {id} has no geometry: draw it, or delete the feature")))?;
        let shape =
            polygons(geom, &to_dem, &areas_of_use, &mut vertices).map_err(|why| bad(format!("polygon {id}{why}")))?;
        if let Err(why) = geo::Validation::check_validation(&shape) {
            return Err(bad(format!(
                "polygon {id} is not a valid polygon ({why}): mend it (QGIS: Vector > Geometry Tools > Check Validity, then Fix Geometries)"
            )));
        }
        areas.push(RangeArea { id, range, shape });
    }
    if areas.is_empty() {
        return Err(bad("holds no polygon".into()));
    }
    Ok(RangeAreas::new(source, areas))
}

/// The layer's CRS's and the DEM's areas of use, and their names.
type AreasOfUse = (Option<crs::Area>, Option<crs::Area>, String, String);

/// A Polygon or MultiPolygon, brought into the DEM's CRS; else what is
/// wrong with it, in words that follow "polygon ID" (" has ...", "'s vertex ...").
fn polygons(
    geom: &Geometry,
    to_dem: &gdal::spatial_ref::CoordTransform,
    (layer_area, dem_area, layer_crs, dem_crs): &AreasOfUse,
    vertices: &mut usize,
) -> Result<MultiPolygon<f64>, String> {
    // GDAL hands a feature without geometry (GeoJSON's null) as a null one.
    // SAFETY: the handle is only compared with null.
    if unsafe { geom.c_geometry() }.is_null() {
        return Err(" has no geometry: draw it, or delete the feature".into());
    }
    if geom.is_empty() {
        return Err(" has an empty geometry: draw it, or delete the feature".into());
    }
    let parts: Vec<Geometry> = match geom.geometry_name().as_str() {
        "POLYGON" => vec![geom.clone()],
        "MULTIPOLYGON" => (0..geom.geometry_count()).map(|i| geom.get_geometry(i).clone()).collect(),
        "" => return Err(" has a geometry of no type GDAL knows: draw it as a polygon".into()),
        other => return Err(format!(" is a {}, not a polygon", other.to_ascii_lowercase())),
    };
    let mut out = Vec::with_capacity(parts.len());
    let mut own = 0;
    for part in parts {
        let mut rings = Vec::new();
        for r in 0..part.geometry_count() {
            let ring = part.get_geometry(r);
            let n = ring.point_count();
            (*vertices, own) = (*vertices + n, own + n);
            if own > MAX_POLYGON_VERTICES {
                return Err(format!(
                    " has more than the {MAX_POLYGON_VERTICES} vertices a polygon may have: simplify it (ogr2ogr -simplify 10)"
                ));
            }
            if *vertices > MAX_VERTICES {
                return Err(format!(
                    " brings the layer past the {MAX_VERTICES} vertices it may have: simplify it (ogr2ogr -simplify 10)"
                ));
            }
            let mut pts = Vec::new();
            ring.get_points(&mut pts);
            let coords: Vec<Coord<f64>> = pts.into_iter().map(|(x, y, _)| Coord { x, y }).collect();
            if coords.iter().any(|c| !c.x.is_finite() || !c.y.is_finite()) {
                return Err(" has coordinates that are no numbers".into());
            }
            if let Some(area) = layer_area {
                area.check(&coords, layer_crs).map_err(|e| format!("'s {e}"))?;
            }
            let (mut xs, mut ys): (Vec<f64>, Vec<f64>) = coords.iter().map(|c| (c.x, c.y)).unzip();
            crs::apply(to_dem, &mut xs, &mut ys).map_err(|_| {
                format!(" cannot be brought from {layer_crs} into the DEM's {dem_crs}: check the layer's CRS")
            })?;
            let moved: Vec<Coord<f64>> = xs.into_iter().zip(ys).map(|(x, y)| Coord { x, y }).collect();
            if let Some(area) = dem_area {
                area.check(&moved, dem_crs).map_err(|e| {
                    format!(" reaches far beyond the DEM's CRS: its {e}; clip it to the region it is for")
                })?;
            }
            rings.push(LineString::from(moved));
        }
        if rings.is_empty() {
            continue;
        }
        let exterior = rings.remove(0);
        out.push(Polygon::new(exterior, rings));
    }
    if out.is_empty() {
        return Err(" has an empty geometry: draw it, or delete the feature".into());
    }
    Ok(MultiPolygon(out))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square(id: &str, range: &str, x0: f64, y0: f64, side: f64) -> RangeArea {
        let ring = vec![(x0, y0), (x0 + side, y0), (x0 + side, y0 + side), (x0, y0 + side), (x0, y0)];
        RangeArea { id: id.into(), range: range.into(), shape: MultiPolygon(vec![Polygon::new(ring.into(), vec![])]) }
    }

    #[test]
    fn a_point_is_in_the_polygons_that_hold_it() {
        let areas = RangeAreas::new(
            "r.gpkg",
            vec![
                square("w", "west", 0.0, 0.0, 100.0),
                square("e", "east", 100.0, 0.0, 100.0),
                square("x", "x", 500.0, 500.0, 1.0),
            ],
        );
        let ids = |x: f64, y: f64| areas.holding(Coord { x, y }).iter().map(|a| a.id.clone()).collect::<Vec<_>>();
        assert_eq!(ids(50.0, 50.0), ["w"]);
        assert_eq!(ids(150.0, 50.0), ["e"]);
        // On the shared border: the first.
        assert_eq!(ids(100.0, 50.0), ["w"]);
        assert!(ids(300.0, 50.0).is_empty());
        // Inside the box of a polygon, outside the polygon: none.
        let tri = RangeArea {
            id: "t".into(),
            range: "t".into(),
            shape: MultiPolygon(vec![Polygon::new(
                vec![(0.0, 0.0), (10.0, 0.0), (0.0, 10.0), (0.0, 0.0)].into(),
                vec![],
            )]),
        };
        let areas = RangeAreas::new("r", vec![tri]);
        assert_eq!(areas.holding(Coord { x: 9.0, y: 9.0 }).len(), 0);
        assert_eq!(areas.holding(Coord { x: 1.0, y: 1.0 }).len(), 1);
    }
}
