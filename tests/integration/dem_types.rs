//! A DEM's cells as whatever type the file holds: a Float32 DEM (whose
//! tiles are held as 32-bit floats) gives the results of a Float64 DEM of
//! the same values, and an Int16 DEM with a scale and offset those of the
//! Float64 DEM of its scaled values, byte for byte.

use crate::common::*;
use gdal::raster::Buffer;
use gdal::DriverManager;
use std::path::Path;

fn tan(d: f64) -> f64 {
    d.to_radians().tan()
}

/// A parabolic slope with ripples, beta about 33 degrees.
fn z(u: f64, v: f64) -> f64 {
    let b = 2.0 * tan(33.0) - tan(10.0);
    let a = (b - tan(10.0)) / 2000.0;
    2400.0 - b * u + a * u * u + 2.0 * (v / 30.0).sin() + 0.7 * (u / 17.0).cos()
}

const COLS: usize = 480;
const ROWS: usize = 300;
const CELL: f64 = 5.0;

/// Writes `cells` (row-major, COLS x ROWS) as a GeoTIFF of type T, with a
/// scale and offset where given.
fn write<T: gdal::raster::GdalType + Copy>(path: &Path, cells: Vec<T>, scale_offset: Option<(f64, f64)>) {
    let driver = DriverManager::get_driver_by_name("GTiff").unwrap();
    let mut ds = driver.create_with_band_type::<T, _>(path, COLS, ROWS, 1).unwrap();
    ds.set_geo_transform(&[X0, CELL, 0.0, Y0, 0.0, -CELL]).unwrap();
    ds.set_spatial_ref(&srs(EPSG)).unwrap();
    let mut band = ds.rasterband(1).unwrap();
    if let Some((scale, offset)) = scale_offset {
        band.set_scale(scale).unwrap();
        band.set_offset(offset).unwrap();
    }
    let mut buf = Buffer::new((COLS, ROWS), cells);
    band.write((0, 0), (COLS, ROWS), &mut buf).unwrap();
}

fn cells(f: impl Fn(f64, f64) -> f64) -> Vec<f64> {
    let mut v = Vec::with_capacity(COLS * ROWS);
    for r in 0..ROWS {
        for c in 0..COLS {
            v.push(f((c as f64 + 0.5) * CELL, (r as f64 + 0.5) * CELL));
        }
    }
    v
}

fn results(d: &Path, dem: &str) -> Vec<(String, Vec<u8>)> {
    let out = d.join(format!("out-{dem}"));
    let r = run(
        &out,
        &["--dem", s(&d.join(dem)), "--paths", s(&d.join("paths.gpkg")), "--p", "0.5,0.9,0.99", "--plots", "false"],
    );
    assert!(r.code == 0 || r.code == 2, "{dem}: {}", r.stderr);
    ["paths.csv", "runout.csv", "profiles.csv", "speeds.csv"]
        .iter()
        .map(|f| (f.to_string(), std::fs::read(out.join(f)).unwrap()))
        .collect()
}

/// paths.gpkg in `d`: `count` paths down the slope, `spacing` m apart.
fn write_paths(d: &Path, count: usize, spacing: f64) {
    let feats: Vec<LineFeature> = (0..count)
        .map(|i| line(&format!("p{i}"), &[(12.0, 30.0 + spacing * i as f64), (2300.0, 40.0 + spacing * i as f64)]))
        .collect();
    write_lines(&d.join("paths.gpkg"), Some(EPSG), &feats);
}

#[test]
fn float32_and_scaled_integer_dems_give_the_float64_results() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    write_paths(d, 8, 170.0);
    // Values a 32-bit float holds exactly, as Float32 and as Float64.
    let exact: Vec<f64> = cells(z).into_iter().map(|v| v as f32 as f64).collect();
    write(&d.join("f32.tif"), exact.iter().map(|&v| v as f32).collect(), None);
    write(&d.join("f64.tif"), exact, None);
    let (a, b) = (results(d, "f32.tif"), results(d, "f64.tif"));
    assert!(a.iter().zip(&b).all(|((_, x), (_, y))| x == y), "Float32 and Float64 DEMs of the same values differ");
    // Int16 decimetres above 1000 m, and the Float64 of what they stand for.
    let raw: Vec<i16> = cells(z).into_iter().map(|v| ((v - 1000.0) / 0.1).round() as i16).collect();
    let scaled: Vec<f64> = raw.iter().map(|&r| r as f64 * 0.1 + 1000.0).collect();
    write(&d.join("i16.tif"), raw, Some((0.1, 1000.0)));
    write(&d.join("scaled.tif"), scaled, None);
    let (a, b) = (results(d, "i16.tif"), results(d, "scaled.tif"));
    for ((name, x), (_, y)) in a.iter().zip(&b) {
        assert!(x == y, "{name}: the scaled Int16 DEM differs from the Float64 of its values");
    }
    // The run found its beta points: the comparison is of real results.
    let rows = read_csv(&d.join("out-f32.tif/paths.csv"));
    assert!(rows.iter().all(|r| r["status"] == "ok"), "{rows:?}");
}

/// An ESRI ASCII grid (a text grid, which GDAL reads from its top for
/// every row) gives the results of the GeoTIFF it was made from, byte for
/// byte: runout reads it once into a tiled copy in the temporary folder,
/// says so, and leaves nothing there after the run.
#[test]
fn an_ascii_grid_gives_the_geotiffs_results_through_one_copy_that_goes() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    write_paths(d, 4, 300.0);
    write(&d.join("f32.tif"), cells(z).into_iter().map(|v| v as f32).collect(), None);
    // Nine significant digits: every 32-bit float as written reads back the same.
    let tif = gdal::Dataset::open(d.join("f32.tif")).unwrap();
    let asc = DriverManager::get_driver_by_name("AAIGrid").unwrap();
    let options = gdal::raster::RasterCreationOptions::from_iter(["SIGNIFICANT_DIGITS=9"]);
    tif.create_copy(&asc, d.join("dem.asc"), &options).unwrap();
    drop(tif);
    let tmp = d.join("tmp");
    std::fs::create_dir(&tmp).unwrap();
    let (out, dem, paths) = (d.join("out-dem.asc"), d.join("dem.asc"), d.join("paths.gpkg"));
    let args = ["--dem", s(&dem), "--paths", s(&paths), "--p", "0.5,0.9,0.99", "--plots", "false"];
    let r = run_env(&out, &args, &[("TMPDIR", s(&tmp))]);
    assert!(r.code == 0 || r.code == 2, "{}", r.stderr);
    assert!(
        r.stderr.contains("is a text grid (AAIGrid)") && r.stderr.contains("gdal_translate -co TILED=YES"),
        "{}",
        r.stderr
    );
    assert_eq!(std::fs::read_dir(&tmp).unwrap().count(), 0, "the tiled copy is gone after the run");
    let tif = results(d, "f32.tif");
    for (name, bytes) in &tif {
        assert!(
            std::fs::read(out.join(name)).unwrap() == *bytes,
            "{name}: the ASCII grid's differs from the GeoTIFF's"
        );
    }
    let rows = read_csv(&out.join("paths.csv"));
    assert!(rows.iter().all(|r| r["status"] == "ok"), "{rows:?}");
    // The grid's CRS given by hand (an .asc whose .prj is lost): the
    // command the warning gives keeps it in the converted file.
    std::fs::remove_file(d.join("dem.prj")).unwrap();
    let given =
        run_env(&d.join("out-given"), &[&args[..], &["--dem-crs", "EPSG:32632"]].concat(), &[("TMPDIR", s(&tmp))]);
    assert!(given.code == 0 || given.code == 2, "{}", given.stderr);
    assert!(given.stderr.contains("`gdal_translate -a_srs EPSG:32632 -co TILED=YES"), "{}", given.stderr);
}
