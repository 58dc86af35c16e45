//! GeoJSON per RFC 7946: WGS84 longitude/latitude, one feature per line.

use super::table::{rounded, Kind, Shape, Table, Value};
use crate::input::crs;
use gdal::spatial_ref::{CoordTransform, SpatialRef};
use geo::Coord;
use serde_json::{Map, Value as Json};
use std::io::Write;
use std::path::Path;

/// Decimals of a degree kept: 1e-7 degrees is about 1 cm.
const DEGREE_DECIMALS: usize = 7;

pub struct Wgs84 {
    transform: CoordTransform,
}

impl Wgs84 {
    pub fn from(srs: &SpatialRef) -> Result<Wgs84, String> {
        Ok(Wgs84 { transform: crs::transform(srs, &crs::wgs84()).map_err(|e| e.to_string())? })
    }

    fn positions(&self, coords: &[Coord<f64>]) -> Result<Vec<geojson::Position>, String> {
        let mut xs: Vec<f64> = coords.iter().map(|c| c.x).collect();
        let mut ys: Vec<f64> = coords.iter().map(|c| c.y).collect();
        crs::apply(&self.transform, &mut xs, &mut ys)?;
        let r = |v: f64| rounded(Some(v), DEGREE_DECIMALS).unwrap();
        Ok(xs.into_iter().zip(ys).map(|(lon, lat)| geojson::Position::from([r(lon), r(lat)])).collect())
    }

    fn geometry(&self, shape: &Shape) -> Result<geojson::Geometry, String> {
        let value = match shape {
            Shape::Point(c) => geojson::GeometryValue::Point { coordinates: self.positions(&[*c])?.remove(0) },
            Shape::Line(cs) => geojson::GeometryValue::LineString { coordinates: self.positions(cs)? },
            Shape::MultiPolygon(polys) => geojson::GeometryValue::MultiPolygon {
                coordinates: polys
                    .iter()
                    .map(|rings| rings.iter().map(|r| self.positions(r)).collect::<Result<Vec<_>, _>>())
                    .collect::<Result<Vec<_>, _>>()?,
            },
        };
        Ok(geojson::Geometry::new(value))
    }
}

/// A GeoJSON layer being written: its header is out, features follow,
/// one per line, as the run's paths finish.
pub struct GeoJsonFile {
    out: std::io::BufWriter<std::fs::File>,
    /// Which of the table's fields are written: those that apply to the run.
    keep: Vec<bool>,
    /// The CRS of the features, to build the transform each chunk (GDAL's
    /// transforms do not move between threads).
    crs_wkt: String,
    written: usize,
}

fn io(e: std::io::Error) -> String {
    super::folder::io_words(&e)
}

impl GeoJsonFile {
    /// `omit`: properties that do not apply to this run (`p` of a
    /// regression run, `sd` of a Gumbel run), left out: QGIS would type a
    /// property null in every feature as text.
    pub fn create(
        name: &str,
        fields: &[super::table::Field],
        omit: &[&str],
        crs_wkt: &str,
        path: &Path,
    ) -> Result<GeoJsonFile, String> {
        let mut out = std::io::BufWriter::new(std::fs::File::create(path).map_err(io)?);
        write!(out, "{{\"type\":\"FeatureCollection\",\"name\":\"{name}\",\"features\":[").map_err(io)?;
        let keep = fields.iter().map(|f| !omit.contains(&f.name)).collect();
        Ok(GeoJsonFile { out, keep, crs_wkt: crs_wkt.to_string(), written: 0 })
    }

    pub fn append(&mut self, table: &Table) -> Result<(), String> {
        if table.rows.is_empty() {
            return Ok(());
        }
        let srs = crs::traditional(SpatialRef::from_wkt(&self.crs_wkt).map_err(|e| e.to_string())?);
        let wgs84 = Wgs84::from(&srs)?;
        for (values, shape) in &table.rows {
            let mut props = Map::new();
            for ((v, f), _) in values.iter().zip(&table.fields).zip(&self.keep).filter(|(_, k)| **k) {
                let j = match (v, f.kind) {
                    (Value::Text(s), _) => Json::String(s.clone()),
                    (Value::Int(i), _) => Json::from(*i),
                    (Value::Bool(b), _) => Json::Bool(*b),
                    (Value::Real(r), Kind::Real(d)) => rounded(*r, d).map_or(Json::Null, Json::from),
                    (Value::Real(r), _) => r.filter(|v| v.is_finite()).map_or(Json::Null, Json::from),
                };
                props.insert(f.name.to_string(), j);
            }
            let feature = geojson::Feature {
                bbox: None,
                geometry: shape.as_ref().map(|s| wgs84.geometry(s)).transpose()?,
                id: None,
                properties: Some(props),
                foreign_members: None,
            };
            let sep = if self.written == 0 { "\n" } else { ",\n" };
            write!(self.out, "{sep}{}", serde_json::to_string(&feature).map_err(|e| e.to_string())?).map_err(io)?;
            self.written += 1;
        }
        Ok(())
    }

    pub fn finish(mut self) -> Result<(), String> {
        writeln!(self.out, "\n]}}").map_err(io)?;
        self.out.flush().map_err(io)
    }
}
