//! Helpers for the end-to-end tests: DEMs and path layers made on the spot,
//! the `runout` binary run on them, its CSV outputs read back.
#![allow(dead_code)]

pub mod fit_case;

use gdal::raster::Buffer;
use gdal::spatial_ref::{AxisMappingStrategy, CoordTransform, SpatialRef};
use gdal::vector::{FieldDefn, Geometry, LayerAccess, LayerOptions, OGRFieldType, OGRwkbGeometryType};
use gdal::DriverManager;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::Command;

/// UTM zone 32N: a projected CRS in metres for the made-up terrain.
pub const EPSG: u32 = 32632;
pub const X0: f64 = 500_000.0;
pub const Y0: f64 = 5_200_000.0;

pub fn srs(epsg: u32) -> SpatialRef {
    let mut s = SpatialRef::from_epsg(epsg).unwrap();
    s.set_axis_mapping_strategy(AxisMappingStrategy::TraditionalGisOrder);
    s
}

/// A DEM of `cols` x `rows` cells of `cell` metres, origin (X0, Y0) at the
/// top-left corner, elevation `z(u, v)` at each cell centre in local metres
/// (u east of X0, v south of Y0).
pub struct DemSpec {
    pub cols: usize,
    pub rows: usize,
    pub cell: f64,
    pub epsg: Option<u32>,
    pub nodata: Option<f64>,
}

impl Default for DemSpec {
    fn default() -> Self {
        DemSpec { cols: 500, rows: 120, cell: 5.0, epsg: Some(EPSG), nodata: Some(-9999.0) }
    }
}

pub fn write_dem(path: &Path, spec: &DemSpec, z: impl Fn(f64, f64) -> f64) {
    let driver = DriverManager::get_driver_by_name("GTiff").unwrap();
    let mut ds = driver.create_with_band_type::<f64, _>(path, spec.cols, spec.rows, 1).unwrap();
    ds.set_geo_transform(&[X0, spec.cell, 0.0, Y0, 0.0, -spec.cell]).unwrap();
    if let Some(e) = spec.epsg {
        ds.set_spatial_ref(&srs(e)).unwrap();
    }
    let mut data = Vec::with_capacity(spec.cols * spec.rows);
    for r in 0..spec.rows {
        for c in 0..spec.cols {
            data.push(z((c as f64 + 0.5) * spec.cell, (r as f64 + 0.5) * spec.cell));
        }
    }
    let mut band = ds.rasterband(1).unwrap();
    if let Some(nd) = spec.nodata {
        band.set_no_data_value(Some(nd)).unwrap();
    }
    let mut buf = Buffer::new((spec.cols, spec.rows), data);
    band.write((0, 0), (spec.cols, spec.rows), &mut buf).unwrap();
}

/// Local metres (u east, v south of the DEM's corner) to map coordinates.
pub fn map(u: f64, v: f64) -> (f64, f64) {
    (X0 + u, Y0 - v)
}

pub struct LineFeature {
    pub id: String,
    pub name: String,
    /// Parts of the geometry (one part: a LineString; more: a MultiLineString).
    pub parts: Vec<Vec<(f64, f64)>>,
}

pub fn line(id: &str, pts: &[(f64, f64)]) -> LineFeature {
    LineFeature {
        id: id.into(),
        name: format!("path {id}"),
        parts: vec![pts.iter().map(|&(u, v)| map(u, v)).collect()],
    }
}

/// Writes lines (coordinates already in `epsg`, or in the DEM CRS) to a
/// vector file of the driver the extension says. `epsg` None: no CRS.
pub fn write_lines(path: &Path, epsg: Option<u32>, features: &[LineFeature]) {
    write_lines_with(path, epsg, features, &[], &[])
}

/// As `write_lines`, with numeric attributes: `fields` names them, and
/// `values[i]` holds feature i's (None: null).
pub fn write_lines_with(
    path: &Path,
    epsg: Option<u32>,
    features: &[LineFeature],
    fields: &[&str],
    values: &[Vec<Option<f64>>],
) {
    let feats = features.iter().map(|f| (f.id.as_str(), f.name.as_str(), lines_geometry(&f.parts))).collect();
    write_vector_with(path, epsg, feats, fields, values)
}

pub fn write_points(path: &Path, epsg: Option<u32>, points: &[(&str, (f64, f64))]) {
    let feats = points
        .iter()
        .map(|(id, (x, y))| {
            let mut g = Geometry::empty(OGRwkbGeometryType::wkbPoint).unwrap();
            g.add_point_2d((*x, *y));
            (*id, "", g)
        })
        .collect();
    write_vector(path, epsg, feats)
}

fn lines_geometry(parts: &[Vec<(f64, f64)>]) -> Geometry {
    let one = |pts: &[(f64, f64)]| {
        let mut g = Geometry::empty(OGRwkbGeometryType::wkbLineString).unwrap();
        for p in pts {
            g.add_point_2d(*p);
        }
        g
    };
    if parts.len() == 1 {
        one(&parts[0])
    } else {
        let mut m = Geometry::empty(OGRwkbGeometryType::wkbMultiLineString).unwrap();
        for p in parts {
            m.add_geometry(one(p)).unwrap();
        }
        m
    }
}

fn write_vector(path: &Path, epsg: Option<u32>, feats: Vec<(&str, &str, Geometry)>) {
    write_vector_with(path, epsg, feats, &[], &[])
}

fn write_vector_with(
    path: &Path,
    epsg: Option<u32>,
    feats: Vec<(&str, &str, Geometry)>,
    fields: &[&str],
    values: &[Vec<Option<f64>>],
) {
    let driver = match path.extension().and_then(|e| e.to_str()) {
        Some("geojson") => "GeoJSON",
        Some("gpkg") => "GPKG",
        Some("shp") => "ESRI Shapefile",
        other => panic!("no driver for {other:?}"),
    };
    let _ = std::fs::remove_file(path);
    let mut ds = DriverManager::get_driver_by_name(driver).unwrap().create_vector_only(path).unwrap();
    let s = epsg.map(srs);
    let layer = ds
        .create_layer(LayerOptions {
            name: "layer",
            srs: s.as_ref(),
            ty: OGRwkbGeometryType::wkbUnknown,
            options: None,
        })
        .unwrap();
    FieldDefn::new("id", OGRFieldType::OFTString).unwrap().add_to_layer(&layer).unwrap();
    FieldDefn::new("name", OGRFieldType::OFTString).unwrap().add_to_layer(&layer).unwrap();
    for name in fields {
        FieldDefn::new(name, OGRFieldType::OFTReal).unwrap().add_to_layer(&layer).unwrap();
    }
    for (k, (id, name, g)) in feats.into_iter().enumerate() {
        let mut f = gdal::vector::Feature::new(layer.defn()).unwrap();
        f.set_field_string(0, id).unwrap();
        f.set_field_string(1, name).unwrap();
        for (j, v) in values.get(k).into_iter().flatten().enumerate() {
            if let Some(v) = v {
                f.set_field_double(2 + j, *v).unwrap();
            }
        }
        f.set_geometry(g).unwrap();
        f.create(&layer).unwrap();
    }
}

/// Transforms map coordinates from one EPSG CRS to another.
pub fn reproject(pts: &[(f64, f64)], from: u32, to: u32) -> Vec<(f64, f64)> {
    let t = CoordTransform::new(&srs(from), &srs(to)).unwrap();
    let mut xs: Vec<f64> = pts.iter().map(|p| p.0).collect();
    let mut ys: Vec<f64> = pts.iter().map(|p| p.1).collect();
    t.transform_coords(&mut xs, &mut ys, &mut []).unwrap();
    xs.into_iter().zip(ys).collect()
}

pub struct Run {
    pub code: i32,
    pub stdout: String,
    pub stderr: String,
    pub out: PathBuf,
}

impl Run {
    pub fn csv(&self, name: &str) -> Vec<HashMap<String, String>> {
        read_csv(&self.out.join(name))
    }

    /// paths.csv row of one path.
    pub fn path(&self, id: &str) -> HashMap<String, String> {
        self.csv("paths.csv").into_iter().find(|r| r["path_id"] == id).unwrap_or_else(|| panic!("no row for path {id}"))
    }
}

/// Runs `runout run` with these arguments, writing into `out`.
pub fn run(out: &Path, args: &[&str]) -> Run {
    run_env(out, args, &[])
}

/// As `run`, with these variables set in runout's environment.
pub fn run_env(out: &Path, args: &[&str], env: &[(&str, &str)]) -> Run {
    let o = Command::new(env!("CARGO_BIN_EXE_runout"))
        .arg("run")
        .args(args)
        .arg("--out")
        .arg(out)
        .env("CI", "1")
        .envs(env.iter().copied())
        .output()
        .expect("runout runs");
    Run {
        code: o.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&o.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&o.stderr).into_owned(),
        out: out.to_path_buf(),
    }
}

pub fn read_csv(path: &Path) -> Vec<HashMap<String, String>> {
    let mut r = csv::Reader::from_path(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let headers = r.headers().unwrap().clone();
    r.records()
        .map(|rec| headers.iter().map(String::from).zip(rec.unwrap().iter().map(String::from)).collect())
        .collect()
}

pub fn num(row: &HashMap<String, String>, key: &str) -> f64 {
    row[key].parse().unwrap_or_else(|_| panic!("{key} = '{}' is not a number", row[key]))
}

pub fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Every file under `dir` with its bytes, sorted by path, but those named
/// in `skip` (a file, or a folder and all in it).
pub fn files_in(dir: &Path, skip: &[&str]) -> Vec<(String, Vec<u8>)> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let e = e.unwrap();
            let name = e.path().strip_prefix(dir).unwrap().display().to_string();
            if skip.iter().any(|s| name == *s || name.starts_with(&format!("{s}/"))) {
                continue;
            }
            if e.file_type().unwrap().is_dir() {
                stack.push(e.path());
            } else {
                let bytes = std::fs::read(e.path()).unwrap();
                out.push((name.clone(), comparable(&name, bytes)));
            }
        }
    }
    out.sort();
    out
}

/// A file's bytes as two runs of the same inputs share them: runout.qgs
/// holds the run's time (its project variable `runout_run_time`, for the
/// atlas pages) and so does report.html (its settings' first row), which
/// are masked; every other file is as it is.
pub fn comparable(name: &str, mut bytes: Vec<u8>) -> Vec<u8> {
    let head = if name.ends_with("runout.qgs") {
        "<variableValues type=\"QStringList\"><value>"
    } else if name.ends_with("report.html") {
        "<tr><th class=\"t\">run at (UTC)</th><td class=\"t\">"
    } else {
        return bytes;
    };
    let text = String::from_utf8(bytes.clone()).unwrap();
    let end_tag = if name.ends_with("report.html") { "</td>" } else { "</value>" };
    let Some(at) = text.find(head).map(|i| i + head.len()) else { return bytes };
    let end = at + text[at..].find(end_tag).unwrap();
    bytes = format!("{}RUN-TIME{}", &text[..at], &text[end..]).into_bytes();
    bytes
}

/// Debian's own Python, the one QGIS's bindings load in.
pub const QGIS_PYTHON: &str = "/usr/bin/python3";

/// A test that cannot run here says so on stderr and is skipped; under
/// CI=true a skip is a failure (CI must run every test).
pub fn skip(why: &str) -> bool {
    assert!(std::env::var("CI").map_or(true, |v| v != "true"), "{why}, and CI (CI=true) must run this test");
    // Past the test harness's capture (which takes only the print macros):
    // a skip is seen in the plain `cargo test` output.
    let _ = std::io::Write::write_all(&mut std::io::stderr(), format!("skipped: {why}\n").as_bytes());
    false
}

/// Whether this test, which needs root (`mount`, `chroot`), can run: it
/// is skipped, saying so, where it cannot.
#[cfg(unix)]
pub fn as_root(what: &str) -> bool {
    // SAFETY: getuid has no preconditions.
    let root = unsafe { libc::getuid() == 0 };
    root || skip(&format!("{what} needs root"))
}

/// QGIS's Python bindings are here; a skip where RUNOUT_SKIP_QGIS is set,
/// and a failure naming the setup command where they are missing.
pub fn qgis_present() -> bool {
    if std::env::var_os("RUNOUT_SKIP_QGIS").is_some() {
        return skip("RUNOUT_SKIP_QGIS is set: the test in real QGIS does not run");
    }
    let ok = Command::new(QGIS_PYTHON).args(["-c", "import qgis.core"]).output().is_ok_and(|o| o.status.success());
    assert!(ok, "QGIS's Python bindings are missing: run `bash .ci/setup --tests` (Debian: qgis, python3-qgis, qgis-providers), or set RUNOUT_SKIP_QGIS=1");
    true
}

/// The report a `tests/qgis/` script wrote as WORK/check.json (harness.py's
/// `finish`), with no error of the script's own; `o` is the script's
/// process, whose stderr says why where it wrote none.
pub fn qgis_report(work: &Path, o: &std::process::Output) -> serde_json::Value {
    let text = std::fs::read_to_string(work.join("check.json"))
        .unwrap_or_else(|_| panic!("the QGIS script wrote nothing: {}", String::from_utf8_lossy(&o.stderr)));
    let c: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(c["errors"], serde_json::json!([]), "{}", c["errors"]);
    c
}

/// Cuts the DEM into `n` x `n` GeoTIFF tiles in `dir`, named by row and column.
pub fn cut_tiles(dem: &Path, dir: &Path, n: usize) {
    std::fs::create_dir_all(dir).unwrap();
    let src = gdal::Dataset::open(dem).unwrap();
    let (cols, rows) = src.raster_size();
    let gt = src.geo_transform().unwrap();
    let band = src.rasterband(1).unwrap();
    let nodata = band.no_data_value();
    let driver = gdal::DriverManager::get_driver_by_name("GTiff").unwrap();
    for r in 0..n {
        for c in 0..n {
            let (c0, c1) = (c * cols / n, (c + 1) * cols / n);
            let (r0, r1) = (r * rows / n, (r + 1) * rows / n);
            let (w, h) = (c1 - c0, r1 - r0);
            let data: gdal::raster::Buffer<f32> =
                band.read_as((c0 as isize, r0 as isize), (w, h), (w, h), None).unwrap();
            let path = dir.join(format!("tile_{r}{c}.tif"));
            let mut ds = driver.create_with_band_type::<f32, _>(&path, w, h, 1).unwrap();
            ds.set_geo_transform(&[gt[0] + c0 as f64 * gt[1], gt[1], 0.0, gt[3] + r0 as f64 * gt[5], 0.0, gt[5]])
                .unwrap();
            ds.set_spatial_ref(&src.spatial_ref().unwrap()).unwrap();
            let mut b = ds.rasterband(1).unwrap();
            if let Some(nd) = nodata {
                b.set_no_data_value(Some(nd)).unwrap();
            }
            let mut data = data;
            b.write((0, 0), (w, h), &mut data).unwrap();
        }
    }
}
