//! Path centrelines (and other vector layers): any layer GDAL opens,
//! brought into the DEM's CRS.

use crate::io::crs;
use crate::io::input::{bad_input, Input, InputError};
use crate::outcome::{AttributeError, GeometryError, PathAttributes};
use gdal::spatial_ref::{CoordTransform, SpatialRef};
use gdal::vector::{Feature, LayerAccess};
use gdal::{Dataset, DatasetOptions, GdalOpenFlags};
use geo::Coord;

/// Most vertices a path (or point) feature may have: a path of 10 km with
/// a vertex every 10 cm. A run holds each path's line in several forms
/// while it writes it (about 450 bytes a vertex of one path): this bounds
/// what one feature can make it hold.
pub const MAX_VERTICES: usize = 100_000;

/// One feature of a vector layer, its geometry in the DEM's CRS.
#[derive(Debug, Clone)]
pub struct VectorFeature {
    /// Position in the layer (0-based), the order outputs keep.
    pub index: usize,
    pub id: String,
    /// The id came from the id attribute (not the feature id).
    pub id_from_field: bool,
    pub name: String,
    /// The attributes, or why one cannot be used.
    pub attributes: Result<PathAttributes, AttributeError>,
    /// The vertices, or why they cannot be used.
    pub coords: Result<Vec<Coord<f64>>, GeometryError>,
    /// Its `range` attribute: the run-out range it names (a preset or a
    /// fit file), where given.
    pub range: Option<String>,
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

/// Which layer to read and how to name its features.
#[derive(Debug, Clone, Copy)]
pub struct LayerSpec<'a> {
    pub input: Input,
    /// The file (or any source GDAL opens).
    pub source: &'a str,
    /// The layer's name, for a source of several layers.
    pub layer: Option<&'a str>,
    /// Attribute holding the id; the feature id where a feature lacks it.
    pub id_field: &'a str,
    /// The id field was asked for by name: a layer without it is an error.
    pub id_field_required: bool,
    /// The flag that chooses the layer, for messages ("--paths-layer").
    pub layer_flag: &'a str,
}

/// Reads path lines.
pub fn read_paths(
    spec: &LayerSpec,
    dem_srs: &SpatialRef,
    report: &mut LayerReport,
) -> Result<Vec<VectorFeature>, InputError> {
    read_layer(spec, dem_srs, Shape::Line, report)
}

/// Reads points (split points, observed run-outs).
pub fn read_points(
    spec: &LayerSpec,
    dem_srs: &SpatialRef,
    report: &mut LayerReport,
) -> Result<Vec<VectorFeature>, InputError> {
    read_layer(spec, dem_srs, Shape::Point, report)
}

/// Where GDAL puts an integer beyond 64 bits (it warns, and reads it so).
const CLAMPED: [&str; 2] = ["9223372036854775807", "-9223372036854775808"];

/// The byte offset of the first escaped NUL (`\u0000`) in a local GeoJSON
/// file: OGR ends a text at a NUL, so an id or name holding one would be
/// read cut short without a word. Read in blocks: a file of any size.
fn json_nul(path: &str) -> Option<u64> {
    use std::io::Read;
    let lower = path.to_ascii_lowercase();
    if !(lower.ends_with(".geojson") || lower.ends_with(".json")) || path.starts_with("/vsi") {
        return None;
    }
    let mut file = std::fs::File::open(path).ok()?;
    let needle = b"\\u0000";
    let mut buf = vec![0u8; 1 << 20];
    let mut carry: Vec<u8> = Vec::new();
    let mut offset = 0u64;
    loop {
        let n = file.read(&mut buf).ok()?;
        if n == 0 {
            return None;
        }
        let mut window = std::mem::take(&mut carry);
        let start = offset - window.len() as u64;
        window.extend_from_slice(&buf[..n]);
        if let Some(i) = window.windows(needle.len()).position(|w| w == needle) {
            return Some(start + i as u64);
        }
        carry = window[window.len().saturating_sub(needle.len() - 1)..].to_vec();
        offset += n as u64;
    }
}

/// Opens a vector source, or says in words why it cannot be.
pub fn open_vector(input: Input, source: &str) -> Result<Dataset, InputError> {
    super::check_file(input, source)?;
    if crs_by_link(source) {
        return Err(bad_input(
            input,
            source,
            "gives its CRS as a link (a GeoJSON crs member of type link), which GDAL would fetch from the network: give it by name instead (\"crs\": {\"type\": \"name\", \"properties\": {\"name\": \"urn:ogc:def:crs:EPSG::N\"}}), or write the layer again with ogr2ogr -a_srs EPSG:N",
        ));
    }
    let options = DatasetOptions { open_flags: GdalOpenFlags::GDAL_OF_VECTOR, ..Default::default() };
    crate::io::gdal_env::forget_messages();
    let opened = Dataset::open_ex(source, options);
    // A CRS the file names that PROJ does not know: GDAL warns and goes on
    // with WGS84, which would blame the coordinates for the file's CRS.
    if opened.is_ok() && crate::io::gdal_env::said("crs not found") {
        return Err(bad_input(
            input,
            source,
            "names a CRS that PROJ does not know (GDAL: crs not found): assign the layer its true CRS (ogr2ogr -a_srs EPSG:N)",
        ));
    }
    opened.map_err(|e| {
        let reason = super::gdal_reason(&e);
        let what = if crate::io::gdal_env::said("GeoJSON object too complex/large") {
            "holds a feature larger than GDAL's GeoJSON reader takes (its limit OGR_GEOJSON_MAX_OBJ_SIZE, 200 MB by default): \
             thin the lines (ogr2ogr -simplify 1), split the feature, or raise the limit (in MB; 0 for none, \
             the whole feature then held in memory)"
                .to_string()
        } else if std::path::Path::new(source).is_dir() {
            "is a folder that holds no vector layer GDAL reads".to_string()
        } else if let Some(why) = super::network_failure(source, &super::said_with(&reason)) {
            why
        } else {
            format!("not a vector format GDAL reads{reason}")
        };
        bad_input(input, source, what)
    })
}

/// Whether a local GeoJSON file gives its CRS as a link (GeoJSON 2008's
/// `"crs": {"type": "link", ...}`): looked for in its first MiB, where a
/// writer puts the member, before the features.
fn crs_by_link(source: &str) -> bool {
    use std::io::Read;
    let Ok(file) = std::fs::File::open(source) else { return false };
    let mut head = Vec::new();
    if file.take(1 << 20).read_to_end(&mut head).is_err() {
        return false;
    }
    let text = String::from_utf8_lossy(&head);
    let compact: String = text.chars().filter(|c| !c.is_whitespace()).collect();
    compact
        .find("\"crs\":{")
        .is_some_and(|i| compact[i..].chars().take(60).collect::<String>().contains("\"type\":\"link\""))
}

/// A number attribute: absent or empty is None; text that is no number is
/// an error.
/// A number attribute: the field's index and whether it is a yes/no field.
type AttributeField = Option<(usize, bool)>;

fn number_attribute(feature: &Feature, idx: AttributeField, name: &'static str) -> Result<Option<f64>, AttributeError> {
    let Some((i, boolean)) = idx else { return Ok(None) };
    let text = feature.field_as_string(i).ok().flatten().unwrap_or_default();
    let text = text.trim();
    if text.is_empty() {
        return Ok(None);
    }
    if boolean {
        let value = if text == "0" { "false" } else { "true" };
        return Err(AttributeError {
            name: name.into(),
            value: value.into(),
            problem: "is yes or no, not a number".into(),
        });
    }
    match text.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(Some(v)),
        _ => Err(AttributeError { name: name.into(), value: format!("'{text}'"), problem: "is not a number".into() }),
    }
}

/// The attributes checked against their physical sense (docs/science.md section 4).
fn attributes(feature: &Feature, idx: [AttributeField; 4]) -> Result<PathAttributes, AttributeError> {
    let a = PathAttributes {
        mu0: number_attribute(feature, idx[0], "mu0")?,
        n: number_attribute(feature, idx[1], "n")?,
        width: number_attribute(feature, idx[2], "width")?,
        beta_x: number_attribute(feature, idx[3], "beta_x_m")?,
    };
    let bad = |name: &str, v: f64, problem: &str| {
        Err(AttributeError { name: name.into(), value: crate::science::numbers::shown(v), problem: problem.into() })
    };
    if let Some(v) = a.mu0.filter(|v| !(0.0..1.0).contains(v)) {
        return bad("mu0", v, "must lie from 0 up to (not including) 1");
    }
    if let Some(v) = a.n.filter(|v| !(0.0..=1.0).contains(v)) {
        return bad("n", v, "must lie between 0 and 1 (McClung 1990, eq. 16)");
    }
    if let Some(v) = a.width.filter(|v| !(*v > 0.0 && *v <= 10_000.0)) {
        return bad("width", v, "must be more than 0 and at most 10 000 m");
    }
    if let Some(v) = a.beta_x.filter(|v| *v <= 0.0) {
        return bad("beta_x_m", v, "must be more than 0 m (the beta point's horizontal distance from the top)");
    }
    Ok(a)
}

fn read_layer(
    spec: &LayerSpec,
    dem_srs: &SpatialRef,
    shape: Shape,
    report: &mut LayerReport,
) -> Result<Vec<VectorFeature>, InputError> {
    let path = spec.source;
    let ds = open_vector(spec.input, path)?;
    if let Some(at) = json_nul(path) {
        return Err(bad_input(
            spec.input,
            path,
            format!(
                "holds a NUL character (\\u0000) at byte {at}, where GDAL would cut an id or a name short: remove it"
            ),
        ));
    }
    let names: Vec<String> = ds.layers().map(|l| l.name()).collect();
    if names.is_empty() {
        return Err(bad_input(spec.input, path, "holds no vector layer"));
    }
    let mut layer = match spec.layer {
        Some(want) => ds.layer_by_name(want).map_err(|_| {
            bad_input(spec.input, path, format!("has no layer '{want}'; its layers are {}", names.join(", ")))
        })?,
        None => {
            if names.len() > 1 {
                report.warnings.push(format!(
                    "{} {path} holds {} layers ({}): reading the first, {}; choose one with {} NAME",
                    spec.input,
                    names.len(),
                    names.join(", "),
                    names[0],
                    spec.layer_flag
                ));
            }
            ds.layer(0).map_err(|e| bad_input(spec.input, path, format!("cannot read its layer: {e}")))?
        }
    };
    let source = match layer.spatial_ref() {
        Some(s) => crs::traditional(s),
        None => {
            report
                .warnings
                .push(format!("{} {path} has no CRS: taking its coordinates to be in the DEM's CRS", spec.input));
            dem_srs.clone()
        }
    };
    let to_dem = crs::transform(&source, dem_srs)?;
    let area = crs::Area::of(&source);
    let field_names: Vec<String> = layer.defn().fields().map(|f| f.name()).collect();
    let real_fields: Vec<bool> =
        layer.defn().fields().map(|f| f.field_type() == gdal::vector::OGRFieldType::OFTReal).collect();
    let find = |want: &str| field_names.iter().position(|n| n == want);
    let find_ci = |want: &str| field_names.iter().position(|n| n.eq_ignore_ascii_case(want));
    let id_idx = find(spec.id_field);
    if id_idx.is_none() && spec.id_field_required {
        return Err(bad_input(
            spec.input,
            path,
            format!(
                "has no field '{}' for the id; its fields are {}: give --id-field one of them",
                spec.id_field,
                if field_names.is_empty() { "none".to_string() } else { field_names.join(", ") }
            ),
        ));
    }
    let name_idx = find("name").or_else(|| find("Name")).or_else(|| find_ci("name"));
    // A number attribute of a yes/no field (GeoJSON's `true`, which GDAL
    // reads as 1) is refused, not taken as 1.
    let boolean = |i: usize| unsafe {
        let defn = gdal_sys::OGR_L_GetLayerDefn(layer.c_layer());
        let field = gdal_sys::OGR_FD_GetFieldDefn(defn, i as i32);
        !field.is_null() && gdal_sys::OGR_Fld_GetSubType(field) == gdal_sys::OGRFieldSubType::OFSTBoolean
    };
    let attr_idx =
        [find_ci("mu0"), find_ci("n"), find_ci("width"), find_ci("beta_x_m")].map(|i| i.map(|i| (i, boolean(i))));
    let range_idx = find_ci("range");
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
        // An id that GDAL reads as a real number beyond 2^53 has lost digits
        // (GDAL 3.12 reads an integer beyond 64 bits so).
        let inexact = id_idx
            .filter(|&i| real_fields[i])
            .and_then(|i| feature.field_as_double(i).ok().flatten())
            .filter(|v| v.abs() >= 9_007_199_254_740_992.0);
        if let (Some(_), Some(id)) = (inexact, field_id.as_deref()) {
            return Err(bad_input(
                spec.input,
                path,
                format!(
                    "holds the path id {id} (feature {index}), a number too large for GDAL to read exactly (it reads it as a real number): the ids as given are lost; store them as text (in GeoJSON \"id\": \"123...\")"
                ),
            ));
        }
        if let Some(clamped) = field_id.as_deref().filter(|id| CLAMPED.contains(id)) {
            return Err(bad_input(
                spec.input,
                path,
                format!(
                    "holds the path id {clamped} (feature {index}), the end of GDAL's 64-bit integers, where GDAL puts any larger one: the ids as given are lost; store them as text (in GeoJSON \"id\": \"123...\")"
                ),
            ));
        }
        let id = field_id.unwrap_or_else(|| fid.to_string());
        let name = name_idx.and_then(|i| feature.field_as_string(i).ok().flatten()).unwrap_or_default();
        let attributes = attributes(&feature, attr_idx);
        let coords = geometry_coords(&feature, shape).and_then(|mut c| {
            if geographic {
                if let Some(bad) = c.iter().find(|p| p.x.abs() > 180.0 || p.y.abs() > 90.0) {
                    return Err(GeometryError::NotLonLat { x: bad.x, y: bad.y, crs: source_name.clone() });
                }
            }
            if let Some(area) = &area {
                area.check(&c, &source_name)?;
            }
            to_dem_crs(&to_dem, &mut c)?;
            Ok(c)
        });
        let range = range_idx
            .and_then(|i| feature.field_as_string(i).ok().flatten())
            .map(|s| s.trim().to_string())
            .filter(|s| !s.is_empty());
        out.push(VectorFeature { index, id, id_from_field, name, attributes, coords, range });
    }
    // A feature without an id takes its feature id, which must not pass for
    // another feature's own id: where one has it, the fallback says "fid-".
    let given: std::collections::HashSet<String> =
        out.iter().filter(|f| f.id_from_field).map(|f| f.id.clone()).collect();
    for f in out.iter_mut().filter(|f| !f.id_from_field && given.contains(&f.id)) {
        f.id = format!("fid-{}", f.id);
    }
    // No feature brought into the DEM's CRS: the layer's CRS is at fault,
    // not its features, and nothing can run.
    if let Some(Err(GeometryError::Transform(e))) = out.first().map(|f| &f.coords) {
        if out.iter().all(|f| matches!(f.coords, Err(GeometryError::Transform(_)))) {
            return Err(bad_input(
                spec.input,
                path,
                format!("not one of its features can be brought from {source_name} into the DEM's CRS ({e}): check the layer's CRS"),
            ));
        }
    }
    Ok(out)
}

fn to_dem_crs(t: &CoordTransform, c: &mut [Coord<f64>]) -> Result<(), GeometryError> {
    let mut xs: Vec<f64> = c.iter().map(|p| p.x).collect();
    let mut ys: Vec<f64> = c.iter().map(|p| p.y).collect();
    crs::apply(t, &mut xs, &mut ys).map_err(GeometryError::Transform)?;
    for (p, (x, y)) in c.iter_mut().zip(xs.into_iter().zip(ys)) {
        *p = Coord { x, y };
    }
    Ok(())
}

fn geometry_coords(feature: &Feature, shape: Shape) -> Result<Vec<Coord<f64>>, GeometryError> {
    let geom = feature.geometry().ok_or(GeometryError::Missing)?;
    // SAFETY: reads the handle only, to tell a null geometry (a GeoJSON
    // geometry GDAL does not know) from a real one.
    if unsafe { geom.c_geometry() }.is_null() {
        return Err(GeometryError::Missing);
    }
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
            0 => return Err(GeometryError::Empty),
            parts => return Err(GeometryError::MultiPart { multi: multi.into(), parts }),
        }
    } else {
        return Err(GeometryError::WrongType { found: name, want: what.into() });
    };
    // Counted before the vertices are read: what one feature can make the
    // run hold is bounded.
    let vertices = part.point_count();
    if vertices > MAX_VERTICES {
        return Err(GeometryError::TooManyVertices { vertices, max: MAX_VERTICES });
    }
    let mut pts = Vec::with_capacity(vertices);
    part.get_points(&mut pts);
    let coords: Vec<Coord<f64>> = pts.into_iter().map(|(x, y, _)| Coord { x, y }).collect();
    if coords.is_empty() {
        return Err(GeometryError::Empty);
    }
    if coords.iter().any(|p| !p.x.is_finite() || !p.y.is_finite()) {
        return Err(GeometryError::NonFinite);
    }
    Ok(coords)
}
