//! A DEM given as a folder or a glob of tiles: the sample DEM cut into a
//! 2 x 2 grid of tiles (the path crosses their borders) gives the very
//! profiles, run-outs and zones of the whole DEM; a tile removed from under
//! the path is that path's error, naming the gap.

use crate::common;
use crate::common::{cut_tiles as cut, read_csv, run, s};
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
        // The project carries the mosaic with it, its tiles named relative
        // to it: the run and the tiles move together.
        let vrt = std::fs::read_to_string(tiled.out.join("dem.vrt")).unwrap();
        assert!(vrt.contains(r#"<SourceFilename relativeToVRT="1">../tiles/tile_00.tif</SourceFilename>"#), "{vrt}");
        assert!(!vrt.contains(&tmp.path().display().to_string()), "no absolute path: {vrt}");
        assert!(std::fs::read_to_string(tiled.out.join("runout.qgs")).unwrap().contains("./dem.vrt"));
    }
    let moved = tempfile::tempdir().unwrap();
    std::fs::rename(&tiles, moved.path().join("tiles")).unwrap();
    let run_dir = tmp.path().join(format!("tiled-{}", tiles.to_string_lossy().len()));
    std::fs::rename(&run_dir, moved.path().join("run")).unwrap();
    let vrt = Dataset::open(moved.path().join("run/dem.vrt")).unwrap();
    let cell: gdal::raster::Buffer<f64> = vrt.rasterband(1).unwrap().read_as((10, 10), (1, 1), (1, 1), None).unwrap();
    let orig: gdal::raster::Buffer<f64> = Dataset::open(sample().join("dem.tif"))
        .unwrap()
        .rasterband(1)
        .unwrap()
        .read_as((10, 10), (1, 1), (1, 1), None)
        .unwrap();
    assert_eq!(cell.data()[0] as f32, orig.data()[0] as f32, "the moved mosaic reads its tiles");
}

/// Tiles that overlap and disagree there are refused, naming both; tiles
/// that overlap and agree are one mosaic.
#[test]
fn overlapping_tiles_must_agree() {
    let tmp = tempfile::tempdir().unwrap();
    let tiles = tmp.path().join("tiles");
    cut(&sample().join("dem.tif"), &tiles, 2);
    // A tile over the middle of the DEM, across all four: once as the DEM
    // has it, once 50 m higher.
    let src = Dataset::open(sample().join("dem.tif")).unwrap();
    let (cols, rows) = src.raster_size();
    let gt = src.geo_transform().unwrap();
    let (c0, r0, w, h) = (cols / 4, rows / 4, cols / 2, rows / 2);
    let data: gdal::raster::Buffer<f32> =
        src.rasterband(1).unwrap().read_as((c0 as isize, r0 as isize), (w, h), (w, h), None).unwrap();
    let write = |shift: f32| {
        let driver = gdal::DriverManager::get_driver_by_name("GTiff").unwrap();
        let mut ds = driver.create_with_band_type::<f32, _>(tiles.join("tile_mid.tif"), w, h, 1).unwrap();
        ds.set_geo_transform(&[gt[0] + c0 as f64 * gt[1], gt[1], 0.0, gt[3] + r0 as f64 * gt[5], 0.0, gt[5]]).unwrap();
        ds.set_spatial_ref(&src.spatial_ref().unwrap()).unwrap();
        let mut b = ds.rasterband(1).unwrap();
        if let Some(nd) = src.rasterband(1).unwrap().no_data_value() {
            b.set_no_data_value(Some(nd)).unwrap();
        }
        let mut shifted = gdal::raster::Buffer::new((w, h), data.data().iter().map(|v| v + shift).collect());
        b.write((0, 0), (w, h), &mut shifted).unwrap();
    };
    write(0.0);
    let agree = run_with(&tmp.path().join("agree"), s(&tiles));
    assert_eq!(agree.code, 0, "{}", agree.stderr);
    write(50.0);
    let r = run_with(&tmp.path().join("disagree"), s(&tiles));
    assert_eq!(r.code, 1, "{}", r.stderr);
    assert!(
        r.stderr.contains("tile_mid.tif: overlaps the tile") && r.stderr.contains("and disagrees with it"),
        "{}",
        r.stderr
    );
    // The two elevations it names are the 50 m apart they were made.
    let words = r.stderr.split("): ").nth(1).unwrap();
    let z: Vec<f64> = words.split(" m").take(2).map(|w| w.rsplit(' ').next().unwrap().parse().unwrap()).collect();
    assert!((z[0] - z[1] - 50.0).abs() < 0.01, "{words}");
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
