//! A GeoPackage holding the map layers in the DEM's CRS.

use super::table::{rounded, Kind, Shape, ShapeKind, Table, Value};
use gdal::spatial_ref::SpatialRef;
use gdal::vector::{Feature, FieldDefn, Geometry, LayerAccess, LayerOptions, OGRFieldType, OGRwkbGeometryType};
use gdal::DriverManager;
use std::path::Path;

/// A fixed timestamp, so that the same inputs give a byte-identical file
/// (GeoPackage records a modification time per layer otherwise), in the
/// form the GeoPackage standard asks (requirement 15: with milliseconds).
pub const FIXED_DATE: &str = "2000-01-01T00:00:00.000Z";

/// A DATETIME field defaulting to the time of writing: QGIS gives no
/// `update_time` when it saves a style into `layer_styles`, and its own
/// table has this default.
fn add_timestamp_field(layer: &impl LayerAccess, name: &str) -> Result<(), String> {
    let name = std::ffi::CString::new(name).map_err(|e| e.to_string())?;
    let now = std::ffi::CString::new("CURRENT_TIMESTAMP").unwrap();
    // SAFETY: the field definition is created, used and destroyed here; OGR
    // copies it into the layer, whose handle outlives this call.
    unsafe {
        let defn = gdal_sys::OGR_Fld_Create(name.as_ptr(), OGRFieldType::OFTDateTime);
        if defn.is_null() {
            return Err("cannot create a DATETIME field".into());
        }
        gdal_sys::OGR_Fld_SetDefault(defn, now.as_ptr());
        let rv = gdal_sys::OGR_L_CreateField(layer.c_layer(), defn, 1);
        gdal_sys::OGR_Fld_Destroy(defn);
        if rv != gdal_sys::OGRErr::OGRERR_NONE {
            return Err(with_gdal_message(gdal::errors::GdalError::OgrError {
                err: rv,
                method_name: "OGR_L_CreateField",
            }));
        }
    }
    Ok(())
}

/// An OGR error with GDAL's own last message on this thread: OGR calls
/// return only a code ("returned error: '6'"), the cause is in the message
/// (a full disk: "database or disk is full").
fn with_gdal_message(e: gdal::errors::GdalError) -> String {
    // SAFETY: CPLGetLastErrorMsg returns GDAL's thread-local, NUL-terminated
    // message buffer, which stays valid until the next GDAL call here.
    let msg = unsafe { std::ffi::CStr::from_ptr(gdal_sys::CPLGetLastErrorMsg()) }.to_string_lossy().into_owned();
    if msg.is_empty() {
        e.to_string()
    } else {
        format!("{e} (GDAL: {msg})")
    }
}

/// A vector file being written through OGR (a GeoPackage of all the map
/// layers, or a FlatGeobuf file of one): its layers are made at the start,
/// and each chunk of paths is appended (in one transaction where the
/// format has them).
pub struct GeoPackage {
    ds: gdal::Dataset,
    transactions: bool,
}

impl GeoPackage {
    /// Creates the file with an empty layer for each table (name, fields,
    /// geometry); `srs` is the layers' CRS.
    pub fn create(path: &Path, srs: &SpatialRef, tables: &[&Table]) -> Result<GeoPackage, String> {
        GeoPackage::create_with("GPKG", path, srs, tables)
    }

    /// As `create`, with OGR's driver `driver` ("GPKG", "FlatGeobuf").
    pub fn create_with(driver: &str, path: &Path, srs: &SpatialRef, tables: &[&Table]) -> Result<GeoPackage, String> {
        let err = with_gdal_message;
        gdal::config::set_config_option("OGR_CURRENT_DATE", FIXED_DATE).map_err(err)?;
        let transactions = driver == "GPKG";
        let ds = DriverManager::get_driver_by_name(driver).map_err(err)?.create_vector_only(path).map_err(err)?;
        let mut g = GeoPackage { ds, transactions };
        if transactions {
            let mut txn = g.ds.start_transaction().map_err(err)?;
            for table in tables {
                create_layer(&mut txn, table, Some(srs))?;
            }
            txn.commit().map_err(err)?;
        } else {
            for table in tables {
                create_layer(&mut g.ds, table, Some(srs))?;
            }
        }
        Ok(g)
    }

    /// Adds a table of its own (layer_styles), in one go.
    pub fn add_table(&mut self, table: &Table) -> Result<(), String> {
        {
            let mut txn = self.ds.start_transaction().map_err(with_gdal_message)?;
            create_layer(&mut txn, table, None)?;
            txn.commit().map_err(with_gdal_message)?;
        }
        self.append(&[table])
    }

    /// Appends the rows of each table to its layer, all in one transaction.
    pub fn append(&mut self, tables: &[&Table]) -> Result<(), String> {
        let err = with_gdal_message;
        if !self.transactions {
            return append_rows(&self.ds, tables);
        }
        let txn = self.ds.start_transaction().map_err(err)?;
        append_rows(&txn, tables)?;
        txn.commit().map_err(err)
    }

    pub fn finish(self) -> Result<(), String> {
        self.ds.close().map_err(with_gdal_message)
    }
}

/// The rows of each table, into its layer of `ds`.
fn append_rows(ds: &gdal::Dataset, tables: &[&Table]) -> Result<(), String> {
    let err = with_gdal_message;
    for table in tables.iter().filter(|t| !t.rows.is_empty()) {
        let layer = ds.layer_by_name(table.name).map_err(err)?;
        for (values, shape) in &table.rows {
            let mut feature = Feature::new(layer.defn()).map_err(err)?;
            for (i, (v, f)) in values.iter().zip(&table.fields).enumerate() {
                match (v, f.kind) {
                    (Value::Text(s), _) => feature.set_field_string(i, s).map_err(err)?,
                    (Value::Int(n), _) => feature.set_field_integer64(i, *n).map_err(err)?,
                    (Value::Bool(b), _) => feature.set_field_integer64(i, *b as i64).map_err(err)?,
                    (Value::Real(r), kind) => {
                        let d = if let Kind::Real(d) = kind { d } else { 6 };
                        match rounded(*r, d) {
                            Some(x) => feature.set_field_double(i, x).map_err(err)?,
                            None => feature.set_field_null(i).map_err(err)?,
                        }
                    }
                }
            }
            if let Some(shape) = shape {
                feature.set_geometry(geometry(shape).map_err(err)?).map_err(err)?;
            }
            feature.create(&layer).map_err(err)?;
        }
    }
    Ok(())
}

/// An empty layer for `table` (its fields, its geometry in `srs`).
fn create_layer(ds: &mut gdal::Dataset, table: &Table, srs: Option<&SpatialRef>) -> Result<(), String> {
    let err = with_gdal_message;
    let ty = match table.shape {
        Some(ShapeKind::Point) => OGRwkbGeometryType::wkbPoint,
        Some(ShapeKind::Line) => OGRwkbGeometryType::wkbLineString,
        Some(ShapeKind::MultiPolygon) => OGRwkbGeometryType::wkbMultiPolygon,
        None => OGRwkbGeometryType::wkbNone,
    };
    let layer = ds
        .create_layer(LayerOptions { name: table.name, srs: table.shape.and(srs), ty, options: None })
        .map_err(err)?;
    for f in &table.fields {
        let t = match f.kind {
            Kind::Timestamp => {
                add_timestamp_field(&layer, f.name)?;
                continue;
            }
            Kind::Text => OGRFieldType::OFTString,
            Kind::Int | Kind::Bool => OGRFieldType::OFTInteger64,
            Kind::Real(_) => OGRFieldType::OFTReal,
        };
        FieldDefn::new(f.name, t).map_err(err)?.add_to_layer(&layer).map_err(err)?;
    }
    Ok(())
}

/// Tables as one GeoPackage.
pub fn write(tables: &[&Table], srs: &SpatialRef, path: &Path) -> Result<(), String> {
    let mut g = GeoPackage::create(path, srs, tables)?;
    g.append(tables)?;
    g.finish()
}

fn geometry(shape: &Shape) -> gdal::errors::Result<Geometry> {
    Ok(match shape {
        Shape::Point(c) => {
            let mut g = Geometry::empty(OGRwkbGeometryType::wkbPoint)?;
            g.add_point_2d((c.x, c.y));
            g
        }
        Shape::Line(cs) => {
            let mut g = Geometry::empty(OGRwkbGeometryType::wkbLineString)?;
            for c in cs {
                g.add_point_2d((c.x, c.y));
            }
            g
        }
        Shape::MultiPolygon(polys) => {
            let mut m = Geometry::empty(OGRwkbGeometryType::wkbMultiPolygon)?;
            for rings in polys {
                let mut g = Geometry::empty(OGRwkbGeometryType::wkbPolygon)?;
                for ring in rings {
                    let mut r = Geometry::empty(OGRwkbGeometryType::wkbLinearRing)?;
                    for c in ring {
                        r.add_point_2d((c.x, c.y));
                    }
                    g.add_geometry(r)?;
                }
                m.add_geometry(g)?;
            }
            m
        }
    })
}
