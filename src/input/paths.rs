//! Path centrelines (and other vector layers): any layer GDAL opens,
//! brought into the DEM's CRS.

use super::{crs, fatal, FatalError};
use gdal::spatial_ref::{CoordTransform, SpatialRef};
use gdal::vector::{Feature, LayerAccess};
use gdal::{Dataset, DatasetOptions, GdalOpenFlags};
use geo::Coord;

/// Per-path model parameters that a path's attributes may carry.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PathAttributes {
    pub mu0: Option<f64>,
    pub n: Option<f64>,
    pub width: Option<f64>,
}

/// One feature of a vector layer, its geometry in the DEM's CRS.
#[derive(Debug, Clone)]
pub struct VectorFeature {
    /// Position in the layer (0-based), the order outputs keep.
    pub index: usize,
    pub id: String,
    /// The id came from the id attribute (not the feature id).
    pub id_from_field: bool,
    pub name: String,
    pub attributes: PathAttributes,
    /// The vertices, or why they cannot be used.
    pub coords: Result<Vec<Coord<f64>>, String>,
}

/// "path 3 (Gar23)", or "path 3" without a name, for messages.
pub fn label(id: &str, name: &str) -> String {
    if name.is_empty() {
        format!("path {id}")
    } else {
        format!("path {id} ({name})")
    }
}

/// What a layer's reading found besides its features.
#[derive(Debug, Default)]
pub struct LayerReport {
    pub warnings: Vec<String>,
}

#[derive(Clone, Copy, PartialEq)]
enum Shape {
    Line,
    Point,
}

/// Reads path lines. `id_field`: attribute holding the path id (the feature
/// id where absent or empty).
pub fn read_paths(
    path: &str,
    id_field: &str,
    dem_srs: &SpatialRef,
    report: &mut LayerReport,
) -> Result<Vec<VectorFeature>, FatalError> {
    read_layer(path, id_field, dem_srs, Shape::Line, report)
}

/// Reads points (split points, observed run-outs).
pub fn read_points(
    path: &str,
    id_field: &str,
    dem_srs: &SpatialRef,
    report: &mut LayerReport,
) -> Result<Vec<VectorFeature>, FatalError> {
    read_layer(path, id_field, dem_srs, Shape::Point, report)
}

fn read_layer(
    path: &str,
    id_field: &str,
    dem_srs: &SpatialRef,
    shape: Shape,
    report: &mut LayerReport,
) -> Result<Vec<VectorFeature>, FatalError> {
    let options = DatasetOptions { open_flags: GdalOpenFlags::GDAL_OF_VECTOR, ..Default::default() };
    let ds = Dataset::open_ex(path, options).map_err(|e| {
        fatal(format!("cannot open vector layer {path}: {e}; check the path and that GDAL reads the format"))
    })?;
    if ds.layer_count() == 0 {
        return Err(fatal(format!("{path} holds no vector layer")));
    }
    if ds.layer_count() > 1 {
        report.warnings.push(format!("{path} holds {} layers: reading the first only", ds.layer_count()));
    }
    let mut layer = ds.layer(0).map_err(|e| fatal(format!("cannot read the layer of {path}: {e}")))?;
    let source = match layer.spatial_ref() {
        Some(s) => crs::traditional(s),
        None => {
            report.warnings.push(format!("{path} has no CRS: taking its coordinates to be in the DEM's CRS"));
            dem_srs.clone()
        }
    };
    let to_dem = crs::transform(&source, dem_srs)?;
    let field_names: Vec<String> = layer.defn().fields().map(|f| f.name()).collect();
    let find = |want: &str| field_names.iter().position(|n| n == want);
    let find_ci = |want: &str| field_names.iter().position(|n| n.eq_ignore_ascii_case(want));
    let id_idx = find(id_field);
    let name_idx = find("name").or_else(|| find("Name")).or_else(|| find_ci("name"));
    let attr_idx = [find_ci("mu0"), find_ci("n"), find_ci("width")];
    let geographic = source.is_geographic();
    let source_name = crs::describe(&source);

    let mut out = Vec::new();
    for (index, feature) in layer.features().enumerate() {
        let fid = feature.fid().unwrap_or(index as u64);
        let field_id = id_idx
            .and_then(|i| feature.field_as_string(i).ok().flatten())
            .map(|s| s.trim().to_string())
            .filter(|s| !s.is_empty());
        let id_from_field = field_id.is_some();
        let id = field_id.unwrap_or_else(|| fid.to_string());
        let name = name_idx.and_then(|i| feature.field_as_string(i).ok().flatten()).unwrap_or_default();
        let number = |i: Option<usize>| i.and_then(|i| feature.field_as_double(i).ok().flatten());
        let attributes =
            PathAttributes { mu0: number(attr_idx[0]), n: number(attr_idx[1]), width: number(attr_idx[2]) };
        let coords = geometry_coords(&feature, shape).and_then(|mut c| {
            if geographic {
                if let Some(bad) = c.iter().find(|p| p.x.abs() > 180.0 || p.y.abs() > 90.0) {
                    return Err(format!(
                        "coordinates ({:.1}, {:.1}) cannot be longitude/latitude, yet the layer says {source_name}: assign the layer its true CRS (ogr2ogr -a_srs EPSG:N)",
                        bad.x, bad.y
                    ));
                }
            }
            to_dem_crs(&to_dem, &mut c)?;
            Ok(c)
        });
        out.push(VectorFeature { index, id, id_from_field, name, attributes, coords });
    }
    Ok(out)
}

fn to_dem_crs(t: &CoordTransform, c: &mut [Coord<f64>]) -> Result<(), String> {
    let mut xs: Vec<f64> = c.iter().map(|p| p.x).collect();
    let mut ys: Vec<f64> = c.iter().map(|p| p.y).collect();
    crs::apply(t, &mut xs, &mut ys).map_err(|e| format!("cannot bring the geometry into the DEM's CRS: {e}"))?;
    for (p, (x, y)) in c.iter_mut().zip(xs.into_iter().zip(ys)) {
        *p = Coord { x, y };
    }
    Ok(())
}

fn geometry_coords(feature: &Feature, shape: Shape) -> Result<Vec<Coord<f64>>, String> {
    let geom = feature.geometry().ok_or("feature has no geometry")?;
    let name = geom.geometry_name();
    let (single, multi, what) = match shape {
        Shape::Line => ("LINESTRING", "MULTILINESTRING", "a line"),
        Shape::Point => ("POINT", "MULTIPOINT", "a point"),
    };
    let part = if name == single {
        geom.clone()
    } else if name == multi {
        match geom.geometry_count() {
            1 => geom.get_geometry(0).clone(),
            0 => return Err("geometry is empty".into()),
            n => {
                return Err(format!(
                    "geometry is a {multi} of {n} parts: give each part its own feature, or merge them into one line"
                ))
            }
        }
    } else {
        return Err(format!("geometry is a {name}, not {what}"));
    };
    let mut pts = Vec::new();
    part.get_points(&mut pts);
    let coords: Vec<Coord<f64>> = pts.into_iter().map(|(x, y, _)| Coord { x, y }).collect();
    if coords.is_empty() {
        return Err("geometry is empty".into());
    }
    if coords.iter().any(|p| !p.x.is_finite() || !p.y.is_finite()) {
        return Err("geometry has non-finite coordinates".into());
    }
    Ok(coords)
}
