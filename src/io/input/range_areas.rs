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
/// bound on what the layer can make the run hold.
pub const MAX_VERTICES: usize = 10_000_000;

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
    let from = lyr.spatial_ref().map(crs::traditional).unwrap_or_else(|| dem_srs.clone());
    let to_dem = crs::transform(&from, dem_srs)?;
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
        let geom = feature.geometry().ok_or_else(|| bad(format!("polygon {id} has no geometry")))?;
        let shape = polygons(geom, &to_dem, &mut vertices).map_err(|why| bad(format!("polygon {id}: {why}")))?;
        areas.push(RangeArea { id, range, shape });
    }
    if areas.is_empty() {
        return Err(bad("holds no polygon".into()));
    }
    Ok(RangeAreas::new(source, areas))
}

/// A Polygon or MultiPolygon, brought into the DEM's CRS.
fn polygons(
    geom: &Geometry,
    to_dem: &gdal::spatial_ref::CoordTransform,
    vertices: &mut usize,
) -> Result<MultiPolygon<f64>, String> {
    let parts: Vec<Geometry> = match geom.geometry_name().as_str() {
        "POLYGON" => vec![geom.clone()],
        "MULTIPOLYGON" => (0..geom.geometry_count()).map(|i| geom.get_geometry(i).clone()).collect(),
        other => return Err(format!("is a {other}, not a polygon")),
    };
    let mut out = Vec::with_capacity(parts.len());
    for part in parts {
        let mut rings = Vec::new();
        for r in 0..part.geometry_count() {
            let ring = part.get_geometry(r);
            *vertices += ring.point_count();
            if *vertices > MAX_VERTICES {
                return Err(format!(
                    "more than {MAX_VERTICES} vertices in the layer: simplify it (ogr2ogr -simplify 10)"
                ));
            }
            let mut pts = Vec::new();
            ring.get_points(&mut pts);
            let (mut xs, mut ys): (Vec<f64>, Vec<f64>) = pts.into_iter().map(|(x, y, _)| (x, y)).unzip();
            crs::apply(to_dem, &mut xs, &mut ys)?;
            rings.push(LineString::from(xs.into_iter().zip(ys).map(|(x, y)| Coord { x, y }).collect::<Vec<_>>()));
        }
        if rings.is_empty() {
            continue;
        }
        let exterior = rings.remove(0);
        out.push(Polygon::new(exterior, rings));
    }
    if out.is_empty() {
        return Err("is empty".into());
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
