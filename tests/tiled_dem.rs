//! A DEM given as a folder or a glob of tiles: the sample DEM cut into a
//! 2 x 2 grid of tiles (the path crosses their borders) gives the very
//! profiles, run-outs and zones of the whole DEM; a tile removed from under
//! the path is that path's error, naming the gap.

mod common;

use common::{cut_tiles as cut, read_csv, run, s};
use gdal::Dataset;
use std::path::{Path, PathBuf};

fn sample() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("samples/avakot")
}

fn args(dem: &str) -> Vec<String> {
    let root = sample();
    [
        "--dem",
        dem,
        "--paths",
        s(&root.join("paths.geojson")),
        "--split-points",
        s(&root.join("split_points.geojson")),
        "--model",
        "ab-austria",
        "--zone-width",
        "80",
    ]
    .iter()
    .map(|a| a.to_string())
    .collect()
}

fn run_with(out: &Path, dem: &str) -> common::Run {
    let a = args(dem);
    run(out, &a.iter().map(String::as_str).collect::<Vec<_>>())
}

#[test]
fn tiles_give_the_profiles_of_the_whole_dem() {
    let tmp = tempfile::tempdir().unwrap();
    let tiles = tmp.path().join("tiles");
    cut(&sample().join("dem.tif"), &tiles, 2);
    let whole = run_with(&tmp.path().join("whole"), s(&sample().join("dem.tif")));
    assert_eq!(whole.code, 0, "{}", whole.stderr);
    // The path crosses tile borders: its profile points lie in several tiles.
    let profile = read_csv(&whole.out.join("profiles.csv"));
    let (gt, size) = {
        let d = Dataset::open(sample().join("dem.tif")).unwrap();
        (d.geo_transform().unwrap(), d.raster_size())
    };
    let mid_x = gt[0] + gt[1] * (size.0 / 2) as f64;
    let mid_y = gt[3] + gt[5] * (size.1 / 2) as f64;
    let quadrants: std::collections::HashSet<(bool, bool)> = profile
        .iter()
        .map(|p| (p["map_x"].parse::<f64>().unwrap() < mid_x, p["map_y"].parse::<f64>().unwrap() < mid_y))
        .collect();
    assert!(quadrants.len() >= 2, "the path stays in one tile: {quadrants:?}");

    for dem in [tiles.to_string_lossy().into_owned(), format!("{}/tile_*.tif", tiles.display())] {
        let tiled = run_with(&tmp.path().join(format!("tiled-{}", dem.len())), &dem);
        assert_eq!(tiled.code, 0, "{dem}: {}", tiled.stderr);
        for f in ["profiles.csv", "paths.csv", "runout.csv", "speeds.csv", "pressure_envelope_polygons.geojson"] {
            let (a, b) = (std::fs::read(whole.out.join(f)).unwrap(), std::fs::read(tiled.out.join(f)).unwrap());
            assert!(a == b, "{dem}: {f} differs from the whole DEM's");
        }
        // The project carries the mosaic with it.
        assert!(tiled.out.join("dem.vrt").exists());
        assert!(std::fs::read_to_string(tiled.out.join("runout.qgs")).unwrap().contains("./dem.vrt"));
    }
}

#[test]
fn a_missing_tile_under_a_path_is_its_error_naming_the_gap() {
    let tmp = tempfile::tempdir().unwrap();
    let tiles = tmp.path().join("tiles");
    cut(&sample().join("dem.tif"), &tiles, 2);
    // The path's top lies in the south-west: take that tile away.
    let whole = run_with(&tmp.path().join("whole"), s(&sample().join("dem.tif")));
    let top = &read_csv(&whole.out.join("profiles.csv"))[0];
    let (x, y): (f64, f64) = (top["map_x"].parse().unwrap(), top["map_y"].parse().unwrap());
    let holder = std::fs::read_dir(&tiles)
        .unwrap()
        .map(|e| e.unwrap().path())
        .find(|p| {
            let d = Dataset::open(p).unwrap();
            let g = d.geo_transform().unwrap();
            let (w, h) = d.raster_size();
            x >= g[0] && x <= g[0] + g[1] * w as f64 && y <= g[3] && y >= g[3] + g[5] * h as f64
        })
        .unwrap();
    std::fs::remove_file(&holder).unwrap();
    let r = run_with(&tmp.path().join("gap"), s(&tiles));
    assert_eq!(r.code, 2, "{}", r.stderr);
    let status = &read_csv(&r.out.join("paths.csv"))[0]["status"];
    assert!(status.starts_with(&format!("no tile of the DEM {} covers", tiles.display())), "{status}");
    assert!(status.contains("a tile is missing there"), "{status}");
}

#[test]
fn tiles_in_two_crs_are_refused_naming_the_tile() {
    let tmp = tempfile::tempdir().unwrap();
    let tiles = tmp.path().join("tiles");
    cut(&sample().join("dem.tif"), &tiles, 2);
    let odd = tiles.join("tile_11.tif");
    let mut ds = Dataset::open_ex(
        &odd,
        gdal::DatasetOptions { open_flags: gdal::GdalOpenFlags::GDAL_OF_UPDATE, ..Default::default() },
    )
    .unwrap();
    ds.set_spatial_ref(&gdal::spatial_ref::SpatialRef::from_epsg(32632).unwrap()).unwrap();
    drop(ds);
    let r = run_with(&tmp.path().join("out"), s(&tiles));
    assert_eq!(r.code, 1);
    assert!(r.stderr.contains("tile_11.tif") && r.stderr.contains("another CRS than the first tile"), "{}", r.stderr);
}
