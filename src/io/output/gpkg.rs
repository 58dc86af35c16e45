//! A GeoPackage holding the map layers in the DEM's CRS.

use super::table::{rounded, Kind, Shape, ShapeKind, Table, Value};
use crate::io::output::error::WriteError;
use gdal::spatial_ref::SpatialRef;
use gdal::vector::{FieldDefn, LayerAccess, LayerOptions, OGRFieldType, OGRwkbGeometryType};
use gdal::DriverManager;
use std::path::Path;

/// A fixed timestamp, so that the same inputs give a byte-identical file
/// (GeoPackage records a modification time per layer otherwise), in the
/// form the GeoPackage standard asks (requirement 15: with milliseconds).
pub const FIXED_DATE: &str = "2000-01-01T00:00:00.000Z";

/// The GeoPackage version written (see `GeoPackage::create_with`).
pub const GPKG_VERSION: &str = "1.2";

/// A DATETIME field defaulting to the time of writing: QGIS gives no
/// `update_time` when it saves a style into `layer_styles`, and its own
/// table has this default.
fn add_timestamp_field(layer: &impl LayerAccess, name: &str) -> Result<(), WriteError> {
    let now = c_text("CURRENT_TIMESTAMP")?;
    // SAFETY: the definition is alive for the call (see `add_field`).
    add_field(layer, name, OGRFieldType::OFTDateTime, |defn| unsafe {
        gdal_sys::OGR_Fld_SetDefault(defn, now.as_ptr())
    })
}

/// A field with its alternative name (the GeoPackage's data columns, which
/// QGIS shows as the field's alias).
fn add_named_field(
    layer: &impl LayerAccess,
    name: &str,
    ty: OGRFieldType::Type,
    words: &str,
) -> Result<(), WriteError> {
    let words = c_text(words)?;
    // SAFETY: the definition is alive for the call (see `add_field`).
    add_field(layer, name, ty, |defn| unsafe { gdal_sys::OGR_Fld_SetAlternativeName(defn, words.as_ptr()) })
}

fn c_text(s: &str) -> Result<std::ffi::CString, WriteError> {
    std::ffi::CString::new(s).map_err(|e| WriteError::Content(e.to_string()))
}

/// A field made through OGR's C API, `set` given its definition before it
/// joins the layer (for what the gdal crate does not set).
fn add_field(
    layer: &impl LayerAccess,
    name: &str,
    ty: OGRFieldType::Type,
    set: impl FnOnce(gdal_sys::OGRFieldDefnH),
) -> Result<(), WriteError> {
    let name = c_text(name)?;
    // SAFETY: the field definition is created, used and destroyed here; OGR
    // copies it into the layer, whose handle outlives this call.
    unsafe {
        let defn = gdal_sys::OGR_Fld_Create(name.as_ptr(), ty);
        if defn.is_null() {
            return Err(WriteError::Gdal("cannot create a field".into()));
        }
        set(defn);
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
fn with_gdal_message(e: gdal::errors::GdalError) -> WriteError {
    WriteError::Gdal(gdal_words(e))
}

/// GDAL's error with its last message, where it left one.
fn gdal_words(e: gdal::errors::GdalError) -> String {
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
/// and each chunk of paths is appended (in transactions of
/// `ROWS_PER_TRANSACTION` rows where the format has them).
///
/// Rows go in feature by feature. GDAL 3.8 and later also take Arrow
/// batches (`OGR_L_WriteArrowBatch`), but for a GeoPackage GDAL turns each
/// batch back into one feature per row (`OGRLayer::WriteArrowBatch`), so a
/// batch saves only the calls per field; the regional bench measures
/// GDAL's own copy of the file both ways.
pub struct GeoPackage {
    ds: gdal::Dataset,
    transactions: bool,
    /// Rows written in the transaction still open (None: none is open).
    open_rows: Option<usize>,
}

/// Rows per GeoPackage transaction, as `ogr2ogr` groups them: at each
/// commit GDAL adds the rows' bounding boxes to the layers' R-trees, and
/// one commit per chunk of paths (40 on 10 000 paths, each touching a dozen
/// layers) made those updates 1.4 times GDAL's own time for the file.
const ROWS_PER_TRANSACTION: usize = 100_000;

impl GeoPackage {
    /// Creates the file with an empty layer for each table (name, fields,
    /// geometry); `srs` is the layers' CRS.
    pub fn create(path: &Path, srs: &SpatialRef, tables: &[&Table]) -> Result<GeoPackage, WriteError> {
        GeoPackage::create_with("GPKG", path, srs, tables)
    }

    /// As `create`, with OGR's driver `driver` ("GPKG", "FlatGeobuf").
    pub fn create_with(
        driver: &str,
        path: &Path,
        srs: &SpatialRef,
        tables: &[&Table],
    ) -> Result<GeoPackage, WriteError> {
        let err = with_gdal_message;
        gdal::config::set_config_option("OGR_CURRENT_DATE", FIXED_DATE).map_err(err)?;
        let transactions = driver == "GPKG";
        // GeoPackage 1.2, which every GDAL since 2.2 reads without a word:
        // GDAL 3.12 writes 1.4 by default, and QGIS 3.22's GDAL 3.6 warns
        // that 1.4 "may only be partially supported".
        let mut options = gdal::cpl::CslStringList::new();
        if transactions {
            options.set_name_value("VERSION", GPKG_VERSION).map_err(err)?;
        }
        let ds = DriverManager::get_driver_by_name(driver)
            .map_err(err)?
            .create_with_band_type_with_options::<u8, _>(path, 0, 0, 0, &options)
            .map_err(err)?;
        let mut g = GeoPackage { ds, transactions, open_rows: None };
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
    pub fn add_table(&mut self, table: &Table) -> Result<(), WriteError> {
        self.add_layer(table, None)
    }

    /// Adds a layer of its own, in one go, its geometry in `srs`.
    pub fn add_layer(&mut self, table: &Table, srs: Option<&SpatialRef>) -> Result<(), WriteError> {
        self.commit()?;
        {
            let mut txn = self.ds.start_transaction().map_err(with_gdal_message)?;
            create_layer(&mut txn, table, srs)?;
            txn.commit().map_err(with_gdal_message)?;
        }
        self.append(&[table])
    }

    /// Appends the rows of each table to its layer, in the open
    /// transaction (one is opened where none is, and committed once it holds
    /// `ROWS_PER_TRANSACTION` rows).
    pub fn append(&mut self, tables: &[&Table]) -> Result<(), WriteError> {
        if !self.transactions {
            return append_rows(&self.ds, tables);
        }
        if self.open_rows.is_none() {
            // SAFETY: a live dataset handle.
            let rv = unsafe { gdal_sys::GDALDatasetStartTransaction(self.ds.c_dataset(), 0) };
            ogr_result(rv, "GDALDatasetStartTransaction")?;
            self.open_rows = Some(0);
        }
        append_rows(&self.ds, tables)?;
        let rows = self.open_rows.unwrap_or(0) + tables.iter().map(|t| t.rows.len()).sum::<usize>();
        self.open_rows = Some(rows);
        if rows >= ROWS_PER_TRANSACTION {
            self.commit()?;
        }
        Ok(())
    }

    /// Commits the open transaction, if any.
    fn commit(&mut self) -> Result<(), WriteError> {
        if self.open_rows.take().is_some() {
            // SAFETY: a live dataset handle with a transaction open.
            let rv = unsafe { gdal_sys::GDALDatasetCommitTransaction(self.ds.c_dataset()) };
            ogr_result(rv, "GDALDatasetCommitTransaction")?;
        }
        Ok(())
    }

    pub fn finish(mut self) -> Result<(), WriteError> {
        self.commit()?;
        self.ds.close().map_err(with_gdal_message)
    }
}

/// An OGR return code as a result, with GDAL's message.
fn ogr_result(rv: gdal_sys::OGRErr::Type, method_name: &'static str) -> Result<(), WriteError> {
    if rv == gdal_sys::OGRErr::OGRERR_NONE {
        Ok(())
    } else {
        Err(with_gdal_message(gdal::errors::GdalError::OgrError { err: rv, method_name }))
    }
}

/// The rows of each table, into its layer of `ds`. One OGR feature per
/// layer is filled again for each row, and each geometry goes in as WKB
/// in one call: the calls per row are one per field, not one per vertex.
fn append_rows(ds: &gdal::Dataset, tables: &[&Table]) -> Result<(), WriteError> {
    let err = with_gdal_message;
    let mut wkb = Vec::new();
    // One buffer for every text value, NUL-terminated for OGR in place.
    let mut text: Vec<u8> = Vec::new();
    for table in tables.iter().filter(|t| !t.rows.is_empty()) {
        let layer = ds.layer_by_name(table.name).map_err(err)?;
        let feature = OwnedFeature::new(&layer)?;
        let f = feature.0;
        for (values, shape) in &table.rows {
            // SAFETY (this block): `f` is a live feature of `layer`'s
            // definition, field indexes are those the layer was made with,
            // and every pointer passed lives for the call.
            unsafe {
                // OGRNullFID: the layer gives the row its id.
                gdal_sys::OGR_F_SetFID(f, -1);
                for (i, (v, field)) in values.iter().zip(&table.fields).enumerate() {
                    let i = i as i32;
                    match (v, field.kind) {
                        (Value::Text(s), _) => {
                            text.clear();
                            // A NUL inside would end OGR's string there: cut it as OGR would.
                            text.extend_from_slice(s.split('\0').next().unwrap_or("").as_bytes());
                            text.push(0);
                            gdal_sys::OGR_F_SetFieldString(f, i, text.as_ptr() as *const std::ffi::c_char);
                        }
                        (Value::Int(n), _) => gdal_sys::OGR_F_SetFieldInteger64(f, i, *n),
                        (Value::Bool(b), _) => gdal_sys::OGR_F_SetFieldInteger64(f, i, *b as i64),
                        (Value::Real(r), kind) => {
                            let d = if let Kind::Real(d) = kind { d } else { 6 };
                            match rounded(*r, d) {
                                Some(x) => gdal_sys::OGR_F_SetFieldDouble(f, i, x),
                                None => gdal_sys::OGR_F_SetFieldNull(f, i),
                            }
                        }
                    }
                }
                if let Some(shape) = shape {
                    wkb.clear();
                    write_wkb(shape, &mut wkb);
                    let mut g: gdal_sys::OGRGeometryH = std::ptr::null_mut();
                    let rv = gdal_sys::OGR_G_CreateFromWkb(
                        wkb.as_ptr() as *const std::ffi::c_void,
                        std::ptr::null_mut(),
                        &mut g,
                        wkb.len() as i32,
                    );
                    ogr_result(rv, "OGR_G_CreateFromWkb")?;
                    // The feature takes the geometry (no copy).
                    gdal_sys::OGR_F_SetGeometryDirectly(f, g);
                } else {
                    gdal_sys::OGR_F_SetGeometryDirectly(f, std::ptr::null_mut());
                }
                ogr_result(gdal_sys::OGR_L_CreateFeature(layer.c_layer(), f), "OGR_L_CreateFeature")?;
            }
        }
    }
    Ok(())
}

/// An OGR feature of a layer's definition, destroyed on drop.
struct OwnedFeature(gdal_sys::OGRFeatureH);

impl OwnedFeature {
    fn new(layer: &gdal::vector::Layer) -> Result<OwnedFeature, WriteError> {
        // SAFETY: the layer's definition is live while the layer is.
        let f = unsafe { gdal_sys::OGR_F_Create(gdal_sys::OGR_L_GetLayerDefn(layer.c_layer())) };
        if f.is_null() {
            return Err(WriteError::Gdal("cannot create an OGR feature".into()));
        }
        Ok(OwnedFeature(f))
    }
}

impl Drop for OwnedFeature {
    fn drop(&mut self) {
        // SAFETY: made by OGR_F_Create and destroyed once, here.
        unsafe { gdal_sys::OGR_F_Destroy(self.0) };
    }
}

/// `shape` as little-endian 2D WKB (ISO 19125: 1 point, 2 line string,
/// 6 multipolygon), appended to `out`.
fn write_wkb(shape: &Shape, out: &mut Vec<u8>) {
    fn head(out: &mut Vec<u8>, ty: u32) {
        out.push(1);
        out.extend_from_slice(&ty.to_le_bytes());
    }
    fn count(out: &mut Vec<u8>, n: usize) {
        out.extend_from_slice(&(n as u32).to_le_bytes());
    }
    fn xy(out: &mut Vec<u8>, c: &geo::Coord) {
        out.extend_from_slice(&c.x.to_le_bytes());
        out.extend_from_slice(&c.y.to_le_bytes());
    }
    match shape {
        Shape::Point(c) => {
            head(out, 1);
            xy(out, c);
        }
        Shape::Line(cs) => {
            head(out, 2);
            count(out, cs.len());
            cs.iter().for_each(|c| xy(out, c));
        }
        Shape::MultiPolygon(polys) => {
            head(out, 6);
            count(out, polys.len());
            for rings in polys {
                head(out, 3);
                count(out, rings.len());
                for ring in rings {
                    count(out, ring.len());
                    ring.iter().for_each(|c| xy(out, c));
                }
            }
        }
    }
}

/// An empty layer for `table` (its fields, its geometry in `srs`).
fn create_layer(ds: &mut gdal::Dataset, table: &Table, srs: Option<&SpatialRef>) -> Result<(), WriteError> {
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
            Kind::Text | Kind::UserText => OGRFieldType::OFTString,
            Kind::Int | Kind::Bool => OGRFieldType::OFTInteger64,
            Kind::Real(_) => OGRFieldType::OFTReal,
        };
        match crate::io::output::layers::alias(f.name) {
            Some(words) => add_named_field(&layer, f.name, t, words)?,
            None => FieldDefn::new(f.name, t).map_err(err)?.add_to_layer(&layer).map_err(err)?,
        }
    }
    Ok(())
}

/// Tables as one GeoPackage.
pub fn write(tables: &[&Table], srs: &SpatialRef, path: &Path) -> Result<(), WriteError> {
    let mut g = GeoPackage::create(path, srs, tables)?;
    g.append(tables)?;
    g.finish()
}
